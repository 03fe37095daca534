// Brute-force twins of the density and force loops (issue 27, "A suite that catches the bugs
// that matter"): small random particle sets with varied masses and h, open and periodic
// boundaries; physics::compute_density and physics::compute_hydro_forces (tree walks, gathered
// candidates, vectorised pair loops) against direct all-pairs sums written here from the
// equations, with the test's own kernel and minimum image (support/independent_sph.hpp).
//
// Density (Springel & Hernquist 2002, eqs. 5-6; Price 2012, J. Comput. Phys. 231, 759):
//   rho_i = sum_j m_j W(r_ij, h_i),  Omega_i = 1 + h_i/(3 rho_i) sum_j m_j dW_ij/dh_i (eq. 47
//   with d = 3), div v_i = -1/(Omega_i rho_i) sum_j m_j v_ij . grad_i W_ij(h_i),
//   curl v_i = |1/(Omega_i rho_i) sum_j m_j v_ij x grad_i W_ij(h_i)|,
// and h_i = eta (m_i/rho_i)^(1/3) at convergence.
// Forces (Price 2012, eqs. 62-63 with Monaghan 1992 viscosity, Price 2008 conductivity):
//   a_i = -sum_j m_j [P_i/(Omega_i rho_i^2) grad W(h_i) + P_j/(Omega_j rho_j^2) grad W(h_j)
//                     + Pi_ij (grad W(h_i) + grad W(h_j))/2],
//   du_i/dt = P_i/(Omega_i rho_i^2) sum_j m_j v_ij . grad W(h_i)
//            + 1/2 sum_j m_j Pi_ij v_ij . (grad W(h_i) + grad W(h_j))/2
//            + sum_j m_j alpha_u v_sig^u (u_i - u_j)/rho_ij r_hat . (grad W(h_i) + grad W(h_j))/2,
// with pair means h_ij, c_ij, rho_ij and the mean Balsara factor in Pi_ij.
// Interface estimate ([hydro] density_estimate = "interface", interface.hpp), with two
// materials of 2.5x different density: rho_i = S_i / (1 - F_i), S_i the same-material sum,
// F_i = sum_{j foreign} m_j W_ij(h_i) / rho_j (solved here by Jacobi sweeps to 1e-15),
// Omega_i = 1 + h_i/(3 rho_i) (dS_i/dh + rho_i dF_i/dh)/(1 - F_i); h, div v, curl v those of
// the standard sums; and a pair of different materials takes P_i/(Omega_i rho_i rho_j) and
// P_j/(Omega_j rho_i rho_j) (Wadsley, Keller & Quinn 2017) in the force and in du/dt.
//
// Tolerances.
//  - Sums (rho, Omega, div v, curl v, a, du/dt): |library - twin| <= 1e-12 S_i, where S_i is
//    the same sum taken over the absolute values of its terms (for rho, rho itself). Each term
//    is ~20 rounded operations (relative error <= 20 * 1.1e-16 = 2.2e-15), the two sides sum the
//    <= ~150 terms in different orders (error <= 150 * 1.1e-16 S_i = 1.7e-14 S_i), so round-off
//    is bounded by ~2e-14 S_i; 1e-12 leaves a factor 50. Pairs right at the support edge may be
//    kept by one side only, but the Wendland C2 kernel and its gradient vanish there (as
//    (1 - q)^3), so they add nothing measurable. A relative bound on S_i and not on the value is
//    what round-off allows where terms cancel (div v, the pressure force in a near-uniform
//    medium).
//  - Smoothing length: |h_i - eta (m_i/rho_i)^(1/3)| <= h_tolerance h_i, the solver's own
//    stopping criterion (Newton steps of relative size <= h_tolerance; the step after the
//    last would be smaller still).
//  - Signal velocity (a max of few-operation values): 1e-12 relative; neighbour counts exact.
//  - Interface densities: the library stops its Jacobi sweeps when no density changed by more
//    than delta = interface_sweep_tolerance (1e-6) in the last one. It starts, as the twin
//    does, from the standard densities (the density field holds no plausible warm start here),
//    so both run the same sequence, and the library's iterate is off the fixed point by at most
//    the sum of the changes still to come. The sweeps oscillate (a denser foreign neighbour
//    lowers F_i and so rho_i: a negative eigenvalue), so the changes shrink every other sweep;
//    with r1 and r2 the largest ratios of changes one and two sweeps apart in the tail of the
//    twin's own sequence, that sum is <= delta (r1 + r2 + r1 r2 + r2^2 + ...) =
//    e = delta (r1 + r2)/(1 - r2) (relative), plus round-off. Omega_i depends on rho_i, the foreign
//    rho_j (each off by <= e) and 1/(1 - F_i) (off by <= k e, k = F_i/(1 - F_i), at most 9 where
//    1 - F_i is floored at 0.1): within (2 + k) e of its |terms| sum.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/forces.hpp"
#include "sph/physics/hydro/interface.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "support/independent_sph.hpp"

namespace {

using sph::Field;
using sph::Particles;
using sph::test::OwnWendlandC2;
using sph::tree::Boundary;
using Vec = std::array<double, 3>;

constexpr double sum_tol = 1e-12;
constexpr double pi = 3.14159265358979323846;

double dot(const Vec& a, const Vec& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Vec& a) {
  return std::sqrt(dot(a, a));
}

// A ball of n particles, centrally concentrated (radius U^(1/2): number density ~ 1/r) so that
// h varies by ~3x from centre to surface, with a free surface; or n particles uniform in the
// periodic unit box. Masses vary by 3x, first-guess h by 2x around eta (m/rho_mean)^(1/3);
// velocities of the order of the sound speed (so that many pairs approach and viscosity
// acts), and u varied so that pressures differ (conductivity acts).
// With two_materials, particles with x < 0 (ball) or x < 1/2 (box) are material 1, the others
// material 2 with 2.5x the mass (so 2.5x the density: an interface across the set).
Particles make_set(bool periodic, std::size_t n, double eta, std::uint64_t seed,
                   bool two_materials) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  Particles p(n);
  sph::test::require_hydro_fields(p);
  p.require(Field::material_id);
  auto x = p.vec(Field::position);
  auto v = p.vec(Field::velocity);
  const double volume = periodic ? 1.0 : 4.0 / 3.0 * pi;
  for (std::size_t i = 0; i < n; ++i) {
    if (periodic) {
      for (int c = 0; c < 3; ++c) x[c][i] = u(rng);
    } else {
      Vec d;
      do d = {s(rng), s(rng), s(rng)};
      while (dot(d, d) > 1 || dot(d, d) < 1e-6);
      const double r = std::sqrt(u(rng)) / norm(d);
      for (int c = 0; c < 3; ++c) x[c][i] = r * d[c];
    }
    for (int c = 0; c < 3; ++c) v[c][i] = s(rng);
    const bool second = two_materials && x[0][i] >= (periodic ? 0.5 : 0.0);
    p.integer(Field::material_id)[i] = second ? 2 : 1;
    const double m_base = (0.5 + u(rng)) / static_cast<double>(n);
    p.real(Field::mass)[i] = (second ? 2.5 : 1.0) * m_base;
    // First guess from the number density n/volume (material 2 is denser by its mass, not by
    // its spacing, so its h is that of material 1).
    p.real(Field::smoothing_length)[i] = eta * std::cbrt(m_base * volume) * (0.7 + 0.7 * u(rng));
    p.real(Field::internal_energy)[i] = 0.5 + u(rng);
  }
  sph::sort_by_morton(p);
  return p;
}

// ---- the density twin ---------------------------------------------------------------------
struct DensityTwin {
  std::vector<double> rho_standard;  // the standard sum, from which h is solved
  std::vector<double> rho, omega, div, curl;
  std::vector<double> omega_scale, div_scale, curl_scale;  // S_i of the header
  std::vector<std::int64_t> count;
  std::size_t bounded = 0;        // particles at the Omega bound
  double k = 0;                   // interface: max F/(1 - F)
  double ratio1 = 0, ratio2 = 0;  // interface: the sweeps' ratios of changes (see the header)
  std::size_t interface_particles = 0, floored = 0;
};

// The interface estimate from per-particle sums S_i, dS_i/dh, and foreign terms (j, m_j W_ij,
// m_j dW_ij/dh): Jacobi sweeps rho_i <- S_i / (1 - F_i) from the standard densities until no
// density changes by more than 1e-14 (the fixed point to round-off).
struct Foreign {
  std::size_t j;
  double mw, mdw;
};
void interface_twin(DensityTwin& t, std::span<const double> h, const std::vector<double>& same,
                    const std::vector<double>& same_dh,
                    const std::vector<std::vector<Foreign>>& foreign) {
  const std::size_t n = h.size();
  // The library's stated safeguard: 1 - F_i is floored at interface_min_fraction (0.1).
  const double floor = sph::physics::interface_min_fraction;
  std::vector<double> rho = t.rho_standard, next(n);
  std::vector<double> changes;
  for (int sweep = 0; sweep < 1000; ++sweep) {
    double change = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (foreign[i].empty()) {
        next[i] = rho[i];
        continue;
      }
      double F = 0;
      for (const Foreign& f : foreign[i]) F += f.mw / rho[f.j];
      next[i] = same[i] / std::max(1 - F, floor);
      change = std::max(change, std::abs(next[i] / rho[i] - 1));
    }
    rho.swap(next);
    // The contraction, while the changes are well above round-off.
    // The tail's ratios of successive changes, one sweep and two sweeps apart, while the
    // changes are small (< 1e-4, the asymptotic regime) but well above round-off.
    if (change < 1e-4 && change > 1e-12 && sweep >= 2) {
      t.ratio1 = std::max(t.ratio1, change / changes.back());
      t.ratio2 = std::max(t.ratio2, change / changes[changes.size() - 2]);
    }
    changes.push_back(change);
    if (change < 1e-14) break;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (foreign[i].empty()) continue;
    ++t.interface_particles;
    double F = 0, dF = 0, dF_abs = 0;
    for (const Foreign& f : foreign[i]) {
      F += f.mw / rho[f.j];
      dF += f.mdw / rho[f.j];
      dF_abs += std::abs(f.mdw) / rho[f.j];
    }
    t.k = std::max(t.k, std::min(F, 1 - floor) / std::max(1 - F, floor));
    t.floored += 1 - F < floor ? 1 : 0;
    const double left = std::max(1 - F, floor);
    t.rho[i] = rho[i];
    const double om = 1 + h[i] / (3 * rho[i]) * (same_dh[i] + rho[i] * dF) / left;
    t.omega[i] = om > 0.2 ? om : 1.0;  // the library's bound, as for the standard Omega
    t.omega_scale[i] = 1 + h[i] / (3 * rho[i]) * (std::abs(same_dh[i]) + rho[i] * dF_abs) / left;
  }
}

DensityTwin density_twin(const Particles& p, const Boundary& b, bool interface) {
  const std::size_t n = p.size();
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  const auto m = p.real(Field::mass);
  const auto h = p.real(Field::smoothing_length);
  DensityTwin t;
  for (auto* a : {&t.rho, &t.omega, &t.div, &t.curl, &t.omega_scale, &t.div_scale, &t.curl_scale})
    a->assign(n, 0.0);
  t.count.assign(n, 0);
  const auto mat = p.integer(Field::material_id);
  std::vector<double> same(n, 0.0), same_dh(n, 0.0);
  std::vector<std::vector<Foreign>> foreign(n);
  for (std::size_t i = 0; i < n; ++i) {
    double rho = 0, drho_dh = 0, drho_dh_abs = 0, div = 0, div_abs = 0, curl_abs = 0;
    Vec curl{0, 0, 0};
    const double H = OwnWendlandC2::gamma() * h[i];
    for (std::size_t j = 0; j < n; ++j) {
      Vec d, vij;
      for (int c = 0; c < 3; ++c) {
        d[c] = sph::test::own_min_image(x[c][i] - x[c][j], b.periodic[c], b.length[c]);
        vij[c] = v[c][i] - v[c][j];
      }
      const double r = norm(d);
      if (!(r < H)) continue;
      ++t.count[i];
      const double mw = m[j] * OwnWendlandC2::W(r, h[i]);
      const double dwdh = m[j] * OwnWendlandC2::dWdh(r, h[i]);
      rho += mw;
      drho_dh += dwdh;
      drho_dh_abs += std::abs(dwdh);
      if (mat[j] == mat[i]) {
        same[i] += mw;
        same_dh[i] += dwdh;
      } else {
        foreign[i].push_back({j, mw, dwdh});
      }
      if (j == i) continue;
      Vec gW;  // grad_i W_ij(h_i) = dW/dr r_ij / r
      const double g = OwnWendlandC2::dWdr(r, h[i]) / r;
      for (int c = 0; c < 3; ++c) gW[c] = g * d[c];
      div += m[j] * dot(vij, gW);
      div_abs += m[j] * std::abs(dot(vij, gW));
      const Vec cr{vij[1] * gW[2] - vij[2] * gW[1], vij[2] * gW[0] - vij[0] * gW[2],
                   vij[0] * gW[1] - vij[1] * gW[0]};
      for (int c = 0; c < 3; ++c) curl[c] += m[j] * cr[c];
      curl_abs += m[j] * norm(vij) * norm(gW);
    }
    t.rho[i] = rho;
    // The library's stated bound (density.cpp, as Phantom guards its grad-h term): Omega <= 0.2
    // (a pathological neighbour set) is replaced by 1, in the force and in div v, curl v alike.
    const double om_raw = 1 + h[i] / (3 * rho) * drho_dh;
    const double om = om_raw > 0.2 ? om_raw : 1.0;
    t.bounded += om_raw > 0.2 ? 0 : 1;
    t.omega[i] = om;
    t.omega_scale[i] = 1 + h[i] / (3 * rho) * drho_dh_abs;
    t.div[i] = -div / (om * rho);
    t.curl[i] = norm(curl) / (om * rho);
    t.div_scale[i] = div_abs / (om * rho);
    t.curl_scale[i] = curl_abs / (om * rho);
  }
  t.rho_standard = t.rho;
  if (interface) interface_twin(t, h, same, same_dh, foreign);
  return t;
}

// ---- the force twin -----------------------------------------------------------------------
struct ForceTwin {
  std::vector<Vec> a;
  std::vector<double> a_scale, du, du_scale, vsig;
  std::size_t pairs = 0;
};

// From the library's density-loop fields (checked by the density twin) and P, c.
// Viscosity and conductivity as the ForceConfig gives them (null: off).
ForceTwin force_twin(const Particles& p, const Boundary& b, const sph::physics::ForceConfig& fc) {
  const bool interface = fc.hydro->density_estimate == sph::scene::DensityEstimate::interface;
  const auto mat = p.integer(Field::material_id);
  const std::size_t n = p.size();
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  const auto m = p.real(Field::mass);
  const auto h = p.real(Field::smoothing_length);
  const auto rho = p.real(Field::density);
  const auto P = p.real(Field::pressure);
  const auto cs = p.real(Field::sound_speed);
  const auto om = p.real(Field::grad_h);
  const auto dv = p.real(Field::velocity_divergence);
  const auto cv = p.real(Field::velocity_curl);
  const auto u = p.real(Field::internal_energy);
  ForceTwin t;
  t.a.assign(n, Vec{0, 0, 0});
  t.a_scale.assign(n, 0);
  t.du.assign(n, 0);
  t.du_scale.assign(n, 0);
  t.vsig.assign(n, 0);
  auto balsara = [&](std::size_t i) {
    return fc.viscosity->balsara ? sph::test::balsara_formula(dv[i], cv[i], cs[i], h[i]) : 1.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    double vsig = 2 * cs[i];  // the library's floor for a particle without approaching pairs
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      Vec d, vij;
      for (int c = 0; c < 3; ++c) {
        d[c] = sph::test::own_min_image(x[c][i] - x[c][j], b.periodic[c], b.length[c]);
        vij[c] = v[c][i] - v[c][j];
      }
      const double r = norm(d);
      const double Hi = OwnWendlandC2::gamma() * h[i], Hj = OwnWendlandC2::gamma() * h[j];
      if (!(r < std::max(Hi, Hj))) continue;
      ++t.pairs;
      // P/(Omega rho^2), or P/(Omega rho_i rho_j) across materials (interface estimate).
      const bool cross = interface && mat[i] != mat[j];
      const double Ai = P[i] / (om[i] * rho[i] * (cross ? rho[j] : rho[i]));
      const double Aj = P[j] / (om[j] * rho[j] * (cross ? rho[i] : rho[j]));
      const double dWi = OwnWendlandC2::dWdr(r, h[i]), dWj = OwnWendlandC2::dWdr(r, h[j]);
      Vec gi, gj, gm;
      for (int c = 0; c < 3; ++c) {
        gi[c] = dWi * d[c] / r;
        gj[c] = dWj * d[c] / r;
        gm[c] = 0.5 * (gi[c] + gj[c]);
      }
      const double w = dot(vij, d);
      const double rho_ij = 0.5 * (rho[i] + rho[j]);
      const double Pi = fc.viscosity ? sph::test::monaghan_formula(
                                           w, r * r, 0.5 * (h[i] + h[j]), 0.5 * (cs[i] + cs[j]),
                                           rho_ij, fc.viscosity->alpha, fc.viscosity->beta,
                                           0.5 * (balsara(i) + balsara(j)))
                                     : 0.0;
      for (int c = 0; c < 3; ++c) t.a[i][c] -= m[j] * (Ai * gi[c] + Aj * gj[c] + Pi * gm[c]);
      t.a_scale[i] +=
          m[j] * (std::abs(Ai) * norm(gi) + std::abs(Aj) * norm(gj) + std::abs(Pi) * norm(gm));
      const double cond = fc.conductivity
                              ? fc.conductivity->alpha_u *
                                    sph::test::conductivity_formula(P[i], P[j], rho_ij) *
                                    (u[i] - u[j]) / rho_ij * dot(d, gm) / r
                              : 0.0;
      const double e[3] = {Ai * dot(vij, gi), 0.5 * Pi * dot(vij, gm), cond};
      for (const double term : e) {
        t.du[i] += m[j] * term;
        t.du_scale[i] += m[j] * std::abs(term);
      }
      vsig = std::max(vsig, sph::test::signal_formula(cs[i], cs[j], w / r));
    }
    t.vsig[i] = vsig;
  }
  return t;
}

struct Case {
  bool periodic;
  bool interface;
  std::size_t n;
  double eta;
  std::uint64_t seed;
};

class HydroLoopsTwin : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const Case c = GetParam();
    boundary = c.periodic ? Boundary::periodic_box({0, 0, 0}, {1, 1, 1}) : Boundary::open();
    hydro.eta = c.eta;
    if (c.interface) hydro.density_estimate = sph::scene::DensityEstimate::interface;
    p = make_set(c.periodic, c.n, c.eta, c.seed, c.interface);
  }
  Boundary boundary;
  sph::scene::HydroConfig hydro;  // Wendland C2, h_tolerance 1e-4
  Particles p;
};

TEST_P(HydroLoopsTwin, DensityHOmegaDivCurlEqualAllPairsSums) {
  sph::tree::NeighbourSearch ns(boundary);
  const auto stats = sph::physics::compute_density(p, ns, hydro, 3);
  const Particles& cp = p;
  const auto m = cp.real(Field::mass);
  const auto h = cp.real(Field::smoothing_length);
  const auto rho = cp.real(Field::density);
  const auto om = cp.real(Field::grad_h);
  const auto dv = cp.real(Field::velocity_divergence);
  const auto cv = cp.real(Field::velocity_curl);
  const auto nn = cp.integer(Field::neighbour_count);
  const bool interface = GetParam().interface;
  const DensityTwin t = density_twin(p, boundary, interface);
  // Interface particles: the sweeps' bound (header), e = delta (r1 + r2)/(1 - r2).
  ASSERT_LT(t.ratio2, 0.9) << "the sweeps barely contract";
  const double e_int =
      sph::physics::interface_sweep_tolerance * (t.ratio1 + t.ratio2) / (1 - t.ratio2);
  // Worst |library - twin| / S_i per quantity (printed: the margin below the tolerance).
  double w_rho = 0, w_h = 0, w_om = 0, w_div = 0, w_curl = 0, w_rho_int = 0, w_om_int = 0;
  std::size_t bad_n = 0;
  std::int64_t pairs = 0;
  double om_min = 1e300, om_max = 0, h_min = 1e300, h_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool at_interface = t.rho[i] != t.rho_standard[i];
    double& wr = at_interface ? w_rho_int : w_rho;
    double& wo = at_interface ? w_om_int : w_om;
    wr = std::max(wr, std::abs(rho[i] - t.rho[i]) / t.rho[i]);
    wo = std::max(wo, std::abs(om[i] - t.omega[i]) / t.omega_scale[i]);
    w_h = std::max(w_h, std::abs(h[i] - hydro.eta * std::cbrt(m[i] / t.rho_standard[i])) / h[i]);
    w_div = std::max(w_div, std::abs(dv[i] - t.div[i]) / t.div_scale[i]);
    w_curl = std::max(w_curl, std::abs(cv[i] - t.curl[i]) / t.curl_scale[i]);
    bad_n += nn[i] != t.count[i];
    pairs += t.count[i];
    om_min = std::min(om_min, t.omega[i]);
    om_max = std::max(om_max, t.omega[i]);
    h_min = std::min(h_min, h[i]);
    h_max = std::max(h_max, h[i]);
  }
  std::cout << "worst |diff|/S: rho " << w_rho << ", Omega " << w_om << ", div v " << w_div
            << ", curl v " << w_curl << "; h relation " << w_h << "; Omega " << om_min << ".."
            << om_max << ", " << t.bounded << " at the bound\n";
  if (interface)
    std::cout << t.interface_particles << " interface particles, F/(1-F) up to " << t.k
              << ", change ratios " << t.ratio1 << ", " << t.ratio2 << ": rho " << w_rho_int
              << ", Omega " << w_om_int << " against " << e_int + sum_tol << ", "
              << (2 + t.k) * e_int + sum_tol << "\n";
  EXPECT_LE(w_rho_int, e_int + sum_tol) << "interface density";
  EXPECT_LE(w_om_int, (2 + t.k) * e_int + sum_tol) << "interface Omega";
  if (interface) {
    EXPECT_GT(t.interface_particles, p.size() / 10);
    EXPECT_EQ(stats.interface_particles, t.interface_particles);
    EXPECT_EQ(stats.interface_floored, t.floored);
    EXPECT_LE(t.floored, t.interface_particles / 20);  // the floor is the exception
  }
  EXPECT_LE(w_rho, sum_tol) << "density";
  EXPECT_LE(w_h, hydro.h_tolerance) << "h = eta (m/rho)^(1/3)";
  EXPECT_LE(w_om, sum_tol) << "Omega";
  EXPECT_LE(w_div, sum_tol) << "div v";
  EXPECT_LE(w_curl, sum_tol) << "curl v";
  EXPECT_EQ(bad_n, 0u) << "neighbour counts";
  EXPECT_EQ(stats.pairs, static_cast<std::size_t>(pairs));
  EXPECT_EQ(stats.clamped, 0u);
  // The sets exercise what they should: Omega away from 1 (the grad-h terms matter), h varying,
  // tens of neighbours each, and the Omega bound met by a few particles at most.
  EXPECT_GT(om_max - om_min, 0.02) << om_min << " " << om_max;
  EXPECT_LE(t.bounded, p.size() / 50);
  EXPECT_GT(h_max / h_min, 1.2);
  EXPECT_GT(pairs, static_cast<std::int64_t>(30 * p.size()));
}

TEST_P(HydroLoopsTwin, AccelerationEnergyRateSignalVelocityEqualAllPairsSums) {
  sph::tree::NeighbourSearch ns(boundary);
  sph::physics::compute_density(p, ns, hydro, 3);
  sph::test::set_ideal_gas(p);
  sph::scene::ArtificialViscosityConfig av;     // alpha 1, beta 2, Balsara on
  sph::scene::ArtificialConductivityConfig ac;  // alpha_u 1
  sph::scene::ArtificialViscosityConfig av_plain;
  av_plain.balsara = false;
  av_plain.alpha = 0.8;
  av_plain.beta = 1.6;
  // The loop's variants: viscosity with Balsara and conductivity; viscosity alone without
  // Balsara; pressure alone.
  struct Config {
    const sph::scene::ArtificialViscosityConfig* av;
    const sph::scene::ArtificialConductivityConfig* ac;
    const char* name;
  };
  for (const Config& c : {Config{&av, &ac, "viscosity (Balsara) + conductivity"},
                          Config{&av_plain, nullptr, "viscosity without Balsara"},
                          Config{nullptr, nullptr, "pressure only"}}) {
    SCOPED_TRACE(c.name);
    sph::physics::ForceConfig fc;
    fc.hydro = &hydro;
    fc.viscosity = c.av;
    fc.conductivity = c.ac;
    const auto stats = sph::physics::compute_hydro_forces(p, ns, fc);
    const ForceTwin t = force_twin(p, boundary, fc);
    const Particles& cp = p;
    const auto a = cp.vec(Field::acceleration);
    const auto du = cp.real(Field::internal_energy_rate);
    const auto vs = cp.real(Field::signal_velocity);
    double w_a = 0, w_du = 0, w_vs = 0;  // worst |library - twin| / S_i
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec diff{a.x[i] - t.a[i][0], a.y[i] - t.a[i][1], a.z[i] - t.a[i][2]};
      w_a = std::max(w_a, norm(diff) / t.a_scale[i]);
      w_du = std::max(w_du, std::abs(du[i] - t.du[i]) / t.du_scale[i]);
      w_vs = std::max(w_vs, std::abs(vs[i] - t.vsig[i]) / t.vsig[i]);
    }
    std::cout << c.name << ": worst |diff|/S: a " << w_a << ", du/dt " << w_du << ", v_sig " << w_vs
              << "\n";
    EXPECT_LE(w_a, sum_tol) << "acceleration";
    EXPECT_LE(w_du, sum_tol) << "du/dt";
    EXPECT_LE(w_vs, sum_tol) << "signal velocity";
    EXPECT_EQ(stats.pairs, t.pairs);
    // Newton's third law in the open set: sum_i m_i a_i = 0 (the pair force is antisymmetric,
    // across materials too), to round-off of the sum of |m_i a_i| terms.
    if (!boundary.any_periodic()) {
      const auto m = cp.real(Field::mass);
      Vec mom{0, 0, 0};
      double scale = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        mom[0] += m[i] * a.x[i];
        mom[1] += m[i] * a.y[i];
        mom[2] += m[i] * a.z[i];
        scale += m[i] * t.a_scale[i];
      }
      EXPECT_LT(norm(mom), sum_tol * scale);
    }
  }
}

// Individual time steps solve only the active particles (issue 20): an active particle's
// density, h, Omega, div v, curl v and neighbour count, and its acceleration, du/dt and signal
// velocity, must be bit for bit those of the pass over all particles (each sums its own
// neighbours in candidate order, whoever else is solved), and an inactive particle's fields
// must not be touched. The interface estimate's density couples neighbours through its
// sweeps (an inactive neighbour keeps its density), so there only the forces are compared.
TEST_P(HydroLoopsTwin, ActiveSubsetEqualsThePassOverAllBitForBit) {
  std::vector<std::uint8_t> active(p.size());
  std::mt19937_64 rng(GetParam().seed + 100);
  for (auto& a : active) a = (rng() % 3 == 0) ? 1 : 0;
  std::size_t n_active = 0;
  for (auto a : active) n_active += a;
  ASSERT_GT(n_active, p.size() / 5);
  ASSERT_LT(n_active, p.size() / 2);
  constexpr double sentinel = -12345.0;
  const auto fill = [](Particles& q, Field f, double value) {
    for (int c = 0; c < sph::component_count(sph::info(f).kind); ++c)
      for (double& x : q.component(f, c)) x = value;
  };

  Particles all = p;
  sph::tree::NeighbourSearch ns_all(boundary);
  sph::physics::compute_density(all, ns_all, hydro, 3);
  if (!GetParam().interface) {
    Particles some = p;
    for (Field f :
         {Field::density, Field::grad_h, Field::velocity_divergence, Field::velocity_curl})
      fill(some, f, sentinel);
    for (auto& k : some.integer(Field::neighbour_count)) k = -7;
    sph::tree::NeighbourSearch ns(boundary);
    sph::physics::compute_density(some, ns, hydro, 3, active);
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (Field f : {Field::smoothing_length, Field::density, Field::grad_h,
                      Field::velocity_divergence, Field::velocity_curl}) {
        const double expected =
            active[i] ? all.real(f)[i] : (f == Field::smoothing_length ? p.real(f)[i] : sentinel);
        ASSERT_EQ(some.real(f)[i], expected) << sph::info(f).name << " of particle " << i
                                             << (active[i] ? " (active)" : " (inactive)");
      }
      ASSERT_EQ(some.integer(Field::neighbour_count)[i],
                active[i] ? all.integer(Field::neighbour_count)[i] : -7)
          << i;
    }
  }

  sph::test::set_ideal_gas(all);
  sph::scene::ArtificialViscosityConfig av;     // alpha 1, beta 2, Balsara on
  sph::scene::ArtificialConductivityConfig ac;  // alpha_u 1
  sph::physics::ForceConfig fc;
  fc.hydro = &hydro;
  fc.viscosity = &av;
  fc.conductivity = &ac;
  Particles some = all;
  sph::physics::compute_hydro_forces(all, ns_all, fc);
  for (Field f : {Field::acceleration, Field::internal_energy_rate, Field::signal_velocity})
    fill(some, f, sentinel);
  sph::tree::NeighbourSearch ns(boundary);
  ns.build(std::as_const(some).vec(Field::position),
           std::as_const(some).real(Field::smoothing_length),
           sph::test::OwnWendlandC2::gamma() * 1.1);
  fc.active = active;
  sph::physics::compute_hydro_forces(some, ns, fc);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (Field f : {Field::acceleration, Field::internal_energy_rate, Field::signal_velocity})
      for (int c = 0; c < sph::component_count(sph::info(f).kind); ++c)
        ASSERT_EQ(some.component(f, c)[i], active[i] ? all.component(f, c)[i] : sentinel)
            << sph::info(f).name << "[" << c << "] of particle " << i
            << (active[i] ? " (active)" : " (inactive)");
}

INSTANTIATE_TEST_SUITE_P(OpenAndPeriodic, HydroLoopsTwin,
                         ::testing::Values(Case{false, false, 400, 1.487, 21},
                                           Case{true, false, 500, 1.2, 22},
                                           Case{false, true, 400, 1.487, 23},
                                           Case{true, true, 800, 1.2, 24}),
                         [](const auto& tp) {
                           return std::string(tp.param.periodic ? "periodic" : "open") +
                                  (tp.param.interface ? "_interface" : "");
                         });

}  // namespace
