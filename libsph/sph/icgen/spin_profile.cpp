// Spinning bodies: the method.
//
// Levels. The spherical profile's rows (one per radius; both sides of a layer boundary are one
// level) are the level surfaces j = 0 (the centre) ... n (the surface); shell j lies between
// levels j-1 and j, holds the spherical profile's mass dm_j there (Lagrangian: the total mass
// and every layer's mass fraction stay exact), and is homogeneous with density rho_j. Level j
// is a spheroid with equatorial and polar semi-axes a_j >= c_j and volume-equivalent radius
// s_j = (a_j^2 c_j)^(1/3). The body is then a sum of homogeneous spheroids (a_j, c_j) with
// density increments rho_j - rho_{j+1}, whose potential is exact on and off each spheroid
// (spheroid_potential), plus the centrifugal -Omega^2 R^2 / 2.
//
// One iteration (WoMa's alternation of potential and density, Ruiz-Bonilla et al. 2021):
//  1. The potential at the equator and the pole of every level, Phi_e,j and Phi_p,j (O(n^2)).
//  2. Shape: each level's equatorial radius moves by the Newton step that makes its equator
//     and pole one equipotential at fixed volume, da = -(Phi_e - Phi_p) / (g_e + 2 g_p c/a),
//     with g ~ G m_j / s_j^2 (minus Omega^2 a at the equator): only the step size, not the
//     answer, depends on that estimate.
//  3. Pressure: a homogeneous shell between two level surfaces has dP = -rho dPhi exactly,
//     so from P_s at the surface inward P_{j-1} = P_j + rho_j (Phi_j - Phi_{j-1}), Phi_j the
//     mean of the level's two values.
//  4. Density: each shell's rho from its layer's relation (profile_layer.hpp: EOS and thermal
//     profile anchored at the layer's top, T continuous across boundaries, adiabats carried
//     by a midpoint step in P) at the shell's mean pressure.
//  5. Volumes: s_j^3 = s_{j-1}^3 + 3 dm_j / (4 pi rho_j), keeping each level's axis ratio.
// Converged when the equator-pole mismatch of every level is below `tolerance` of its
// potential and no shell density changes by more than `tolerance`.
//
// Accuracy. A uniform body is one Maclaurin spheroid, which the spheroids represent exactly;
// its level surfaces are similar spheroids, so the method reproduces Maclaurin's relation
// Omega^2 / (pi G rho) = 2 sqrt(1-e^2) (3 - 2 e^2) asin(e) / e^3 - 6 (1 - e^2) / e^2 to the
// iteration's tolerance. For a centrally condensed body the true level surfaces are not quite
// spheroids (their deviation is of order the flattening squared, Zharkov & Trubitsyn 1978),
// which is the approximation WoMa makes too. With Omega = 0 the shells reproduce the spherical
// profile to the second-order error of the homogeneous-shell discretisation (~1e-6 on 1000
// rows).
#include "sph/icgen/spin_profile.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/icgen/profile_layer.hpp"

namespace sph::icgen {
namespace {

constexpr double pi = constants::pi;

std::string fmt(double x) {
  return format_number(x, 6);
}

/// One midpoint step of an adiabatic layer's temperature from (P, T) to P_below: T at the
/// mean pressure and at P_below.
void adiabat_step(const ProfileLayer& L, double P, double T, double P_below, double& T_mid,
                  double& T_below) {
  const double P_mid = 0.5 * (P + P_below);
  T_mid = T + L.eos.adiabatic_dT_dP(P, T) * (P_mid - P);
  T_below = T + L.eos.adiabatic_dT_dP(P_mid, T_mid) * (P_below - P);
}

/// Walks the layers from the outermost inward, each from its top level down, with T
/// continuous across boundaries (an adiabat carried by adiabat_step): at_top(layer, relation,
/// top level), then per shell j shell(layer, relation, j, T at its mean pressure, density at
/// level j - 1), T[j - 1] set before the call.
template <class AtTop, class Shell>
void walk_layers(const ProfileSpec& spec, const std::vector<std::size_t>& top,
                 const std::vector<int>& layer, const std::vector<double>& P,
                 std::vector<double>& T, AtTop at_top, Shell shell) {
  T.back() = spec.surface_temperature;
  for (std::size_t kk = spec.layers.size(); kk-- > 0;) {
    const std::size_t jt = top[kk];
    const ProfileLayer& L = spec.layers[kk];
    const LayerRelation rel = LayerRelation::anchored(L, P[jt], T[jt]);
    const bool adiabatic = L.thermal.kind == ThermalKind::adiabatic;
    at_top(kk, rel, jt);
    double T_state = T[jt];
    for (std::size_t j = jt; j >= 1 && layer[j - 1] == static_cast<int>(kk); --j) {
      double T_mid = T_state, T_below = T_state;
      if (adiabatic) adiabat_step(L, P[j], T_state, P[j - 1], T_mid, T_below);
      T_state = T_below;
      double rho_below = 0;
      rel.local(P[j - 1], T_state, rho_below, T[j - 1]);
      shell(kk, rel, j, T_mid, rho_below);
      rel.accept(P[j - 1], T_state);
    }
  }
}

}  // namespace

double spheroid_potential(double a, double c, double R, double z) {
  const double a2 = a * a, c2 = c * c, R2 = R * R, z2 = z * z;
  const double k2 = std::max(a2 - c2, 0.0);
  // w0^2 = c^2 + lambda, lambda the ellipsoidal coordinate of the point (0 inside): the larger
  // root of R^2 / (a^2 + l) + z^2 / (c^2 + l) = 1.
  double w0 = c;
  if (R2 * c2 + z2 * a2 > a2 * c2) {
    const double b = a2 + c2 - R2 - z2, q = a2 * c2 - R2 * c2 - z2 * a2;  // q < 0 outside
    const double root = std::sqrt(b * b - 4 * q);
    const double lambda = b > 0 ? -2 * q / (b + root) : 0.5 * (root - b);
    w0 = std::sqrt(c2 + lambda);
  }
  // Phi = -pi G rho a^2 c [J0 - R^2 J1 - z^2 J3] with the index integrals
  //   J0 = int du / ((a^2+u) sqrt(c^2+u)), J1 = int du / ((a^2+u)^2 sqrt(c^2+u)),
  //   J3 = int du / ((a^2+u) (c^2+u)^(3/2)) from lambda to infinity; with k^2 = a^2 - c^2 and
  // x = k / w0: J0 = 2 atan(x) / k, J1 = (atan(x)/k - w0/(w0^2+k^2)) / k^2,
  // J3 = 2 (1/w0 - atan(x)/k) / k^2, or their series in x^2 near the sphere (x < 0.1, 8 terms:
  // truncation below 1e-16, where the closed forms lose digits to cancellation).
  const double w2 = w0 * w0, x2 = k2 / w2;
  double J0, J1, J3;
  if (x2 < 1e-2) {
    double t = 1, s0 = 0, s1 = 0, s3 = 0;
    for (int n = 0; n < 8; ++n, t *= -x2) {
      s0 += t / (2 * n + 1);
      s1 += t * (2 * n + 2) / (2 * n + 3);
      s3 += t / (2 * n + 3);
    }
    J0 = 2 * s0 / w0;
    J1 = s1 / (w2 * w0);
    J3 = 2 * s3 / (w2 * w0);
  } else {
    const double k = std::sqrt(k2), at = std::atan(k / w0);
    J0 = 2 * at / k;
    J1 = (at / k - w0 / (w2 + k2)) / k2;
    J3 = 2 * (1 / w0 - at / k) / k2;
  }
  return -pi * a2 * c * (J0 - R2 * J1 - z2 * J3);
}

void SpinProfile::spheroid_at(double s, double& a, double& c) const {
  const auto& pts = equivalent.points;
  if (pts.size() < 2 || s <= 0) {
    a = c = std::max(s, 0.0);
    return;
  }
  // The axis ratios a/s and c/s, linear in s between rows (the centre takes the first level's).
  auto ratio = [&](std::size_t i, double& ra, double& rc) {
    std::size_t k = i;
    while (k + 1 < pts.size() && pts[k].r <= 0) ++k;
    ra = equatorial[k] / pts[k].r;
    rc = polar[k] / pts[k].r;
  };
  const auto hi = std::upper_bound(pts.begin(), pts.end(), s,
                                   [](double x, const ProfilePoint& p) { return x < p.r; });
  if (hi == pts.end()) {
    double ra, rc;
    ratio(pts.size() - 1, ra, rc);
    a = ra * s;
    c = rc * s;
    return;
  }
  const std::size_t i1 = static_cast<std::size_t>(hi - pts.begin()), i0 = i1 - 1;
  double ra0, rc0, ra1, rc1;
  ratio(i0, ra0, rc0);
  ratio(i1, ra1, rc1);
  const double w = (s - pts[i0].r) / (pts[i1].r - pts[i0].r);
  a = s * (ra0 + w * (ra1 - ra0));
  c = s * (rc0 + w * (rc1 - rc0));
}

SpinProfile solve_spin_profile(const ProfileSpec& spec, const Profile& spherical,
                               const SpinOptions& o) {
  if (!(o.period > 0) || !std::isfinite(o.period))
    throw InputError("--spin-period",
                     "must be a positive number of hours, got " + fmt(o.period / 3600) + " h");
  const double G = spec.gravitational_constant, M = spherical.mass;
  const double Omega = 2 * pi / o.period;

  // Levels and shells from the rows (see the header note).
  std::vector<double> m{0.0}, s{0.0}, P;
  std::vector<int> layer;  // per shell j = 1..n, at index j - 1
  P.push_back(spherical.points.front().P);
  const auto& rows = spherical.points;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (!(rows[i].r > rows[i - 1].r)) continue;  // the outer side of a boundary: same level
    m.push_back(rows[i].m);
    s.push_back(rows[i].r);
    P.push_back(rows[i].P);
    layer.push_back(rows[i].layer);
  }
  const std::size_t n = s.size() - 1;
  if (n < 4) throw InputError("profile", "too few rows for a spinning body");
  m[n] = M;
  std::vector<double> dm(n + 1, 0.0), rho(n + 2, 0.0), a(s), c(s);
  for (std::size_t j = 1; j <= n; ++j) {
    dm[j] = m[j] - m[j - 1];
    rho[j] = dm[j] / ((4 * pi / 3) * (std::pow(s[j], 3) - std::pow(s[j - 1], 3)));
  }
  const std::size_t n_layers = spec.layers.size();
  // Top level of each layer.
  std::vector<std::size_t> top(n_layers, 0);
  for (std::size_t j = 1; j <= n; ++j) top[static_cast<std::size_t>(layer[j - 1])] = j;

  std::vector<double> phi_e(n + 1), phi_p(n + 1), phi(n + 1), T(n + 1);
  std::vector<double> ratio(n + 1, 1.0);  // each level's c / a, as the shape step sets it
  SpinProfile out;
  out.period = o.period;
  out.angular_velocity = Omega;
  double mismatch = 0, change = 0;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    // 1. Potentials at the axis points of every level and at the centre.
    auto potential = [&](double R, double z) {
      double sum = 0;
      for (std::size_t k = 1; k <= n; ++k)
        sum += (rho[k] - rho[k + 1]) * spheroid_potential(a[k], c[k], R, z);
      return G * sum;
    };
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j <= n; ++j) {
      phi_e[j] = potential(a[j], 0.0) - 0.5 * Omega * Omega * a[j] * a[j];
      phi_p[j] = j == 0 ? phi_e[0] : potential(0.0, c[j]);
    }
    mismatch = 0;
    for (std::size_t j = 0; j <= n; ++j) {
      phi[j] = 0.5 * (phi_e[j] + phi_p[j]);
      mismatch = std::max(mismatch, std::abs(phi_e[j] - phi_p[j]) / std::abs(phi[j]));
    }
    // 2. Shapes at fixed volume.
    for (std::size_t j = 1; j <= n; ++j) {
      const double g_p = G * m[j] / (s[j] * s[j]), g_e = g_p - Omega * Omega * a[j];
      if (!(g_e > 0))
        throw InputError("--spin-period",
                         fmt(o.period / 3600) +
                             " h is faster than the body can hold: at "
                             "equivalent radius " +
                             fmt(s[j]) + " m the centrifugal acceleration " +
                             fmt(Omega * Omega * a[j]) + " m/s^2 exceeds gravity " + fmt(g_p) +
                             " m/s^2 (a critical period is about " +
                             fmt(2 * pi * std::sqrt(std::pow(a[n], 3) / (G * M)) / 3600) + " h)");
      const double da = -(phi_e[j] - phi_p[j]) / (g_e + 2 * g_p * c[j] / a[j]);
      const double a_new = a[j] + da;
      ratio[j] = std::pow(s[j] / a_new, 3);  // c/a at the same volume
      if (!(ratio[j] > 0.05) || !(ratio[j] <= 1.0 + 1e-6))
        throw NumericalError("spin profile: level " + std::to_string(j) + " (s = " + fmt(s[j]) +
                             " m) reached axis ratio " + fmt(ratio[j]) + " at iteration " +
                             std::to_string(it) +
                             ": the spin is near or past what the body "
                             "can hold");
      // A level of vanishing spin may come out prolate by rounding (1e-12 with clang 14):
      // held spherical.
      ratio[j] = std::min(ratio[j], 1.0);
    }
    // 3. Pressures from the surface inward.
    P[n] = spec.surface_pressure;
    for (std::size_t j = n; j >= 1; --j) P[j - 1] = P[j] + rho[j] * (phi[j] - phi[j - 1]);
    // 4. Shell densities from each layer's relation, outermost layer first.
    change = 0;
    walk_layers(
        spec, top, layer, P, T, [](std::size_t, const LayerRelation&, std::size_t) {},
        [&](std::size_t, const LayerRelation& rel, std::size_t j, double T_mid, double) {
          double rho_new = 0, T_out = 0;
          rel.local(0.5 * (P[j] + P[j - 1]), T_mid, rho_new, T_out);
          change = std::max(change, std::abs(rho_new / rho[j] - 1));
          rho[j] = rho_new;
        });
    // 5. Volumes, with the new axis ratios.
    for (std::size_t j = 1; j <= n; ++j) {
      s[j] = std::cbrt(std::pow(s[j - 1], 3) + dm[j] / ((4 * pi / 3) * rho[j]));
      a[j] = s[j] / std::cbrt(ratio[j]);
      c[j] = s[j] * std::cbrt(ratio[j] * ratio[j]);
    }
    if (mismatch < o.tolerance && change < o.tolerance) break;
  }
  if (it == o.max_iterations)
    throw NumericalError("spin profile: no convergence in " + std::to_string(it) +
                         " iterations (potential mismatch " + fmt(mismatch) + ", density change " +
                         fmt(change) + ")");
  out.iterations = it + 1;
  out.potential_mismatch = mismatch;
  out.density_change = change;

  // The spherical equivalent, rows centre first (built outside in, both sides of each
  // boundary), and the figure's moments.
  Profile& eq = out.equivalent;
  eq.mass = M;
  eq.radius = s[n];
  eq.layer_radii.assign(n_layers, 0.0);
  eq.P_boundaries.assign(n_layers, 0.0);
  eq.T_boundaries.assign(n_layers, 0.0);
  eq.material_ids.assign(n_layers, 0);
  out.layer_equatorial_radii.assign(n_layers, 0.0);
  out.layer_polar_radii.assign(n_layers, 0.0);
  std::vector<ProfilePoint> rev;
  std::vector<double> rev_a, rev_c;
  auto row = [&](std::size_t kk, std::size_t j, double rho_j, double T_j) {
    const ProfileLayer& L = spec.layers[kk];
    ProfilePoint p;
    p.r = s[j];
    p.m = m[j];
    p.P = P[j];
    p.rho = rho_j;
    p.T = T_j;
    p.u = L.eos.internal_energy(p.rho, p.T);
    p.material_id = L.eos.material_id;
    p.layer = static_cast<int>(kk);
    rev.push_back(p);
    rev_a.push_back(a[j]);
    rev_c.push_back(c[j]);
  };
  walk_layers(
      spec, top, layer, P, T,
      [&](std::size_t kk, const LayerRelation& rel, std::size_t jt) {
        eq.layer_radii[kk] = s[jt];
        eq.P_boundaries[kk] = P[jt];
        eq.T_boundaries[kk] = T[jt];
        eq.material_ids[kk] = spec.layers[kk].eos.material_id;
        out.layer_equatorial_radii[kk] = a[jt];
        out.layer_polar_radii[kk] = c[jt];
        double rho_top = 0, T_top = 0;
        rel.local(P[jt], T[jt], rho_top, T_top);
        row(kk, jt, rho_top, T_top);
      },
      [&](std::size_t kk, const LayerRelation&, std::size_t j, double, double rho_below) {
        row(kk, j - 1, rho_below, T[j - 1]);
      });
  eq.points.assign(rev.rbegin(), rev.rend());
  out.equatorial.assign(rev_a.rbegin(), rev_a.rend());
  out.polar.assign(rev_c.rbegin(), rev_c.rend());
  eq.P_center = eq.points.front().P;
  eq.rho_center = eq.points.front().rho;
  eq.T_center = eq.points.front().T;
  eq.tolerance = spherical.tolerance;
  eq.centre_mass_residual = spherical.centre_mass_residual;
  eq.ode_relative_tolerance = spherical.ode_relative_tolerance;
  eq.ode_absolute_tolerance = spherical.ode_absolute_tolerance;
  eq.root_iterations = spherical.root_iterations;
  double C = 0, A = 0;
  for (std::size_t k = 1; k <= n; ++k) {
    const double mk = (rho[k] - rho[k + 1]) * (4 * pi / 3) * a[k] * a[k] * c[k];
    C += mk * 0.4 * a[k] * a[k];
    A += mk * 0.2 * (a[k] * a[k] + c[k] * c[k]);
  }
  eq.moment_of_inertia_factor = (2 * A + C) / 3 / (M * s[n] * s[n]);
  out.equatorial_radius = a[n];
  out.polar_radius = c[n];
  out.flattening = 1 - c[n] / a[n];
  out.J2 = (C - A) / (M * a[n] * a[n]);
  out.polar_moment_of_inertia = C;
  out.angular_momentum = C * Omega;
  return out;
}

}  // namespace sph::icgen
