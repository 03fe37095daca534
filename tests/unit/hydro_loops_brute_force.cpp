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
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/forces.hpp"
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
Particles make_set(bool periodic, std::size_t n, double eta, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  Particles p(n);
  sph::test::require_hydro_fields(p);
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
    const double m = (0.5 + u(rng)) / static_cast<double>(n);
    p.real(Field::mass)[i] = m;
    p.real(Field::smoothing_length)[i] =
        eta * std::cbrt(m * volume) * (0.7 + 0.7 * u(rng));  // rho_mean ~ 1/volume
    p.real(Field::internal_energy)[i] = 0.5 + u(rng);
  }
  sph::sort_by_morton(p);
  return p;
}

// ---- the density twin ---------------------------------------------------------------------
struct DensityTwin {
  std::vector<double> rho, omega, div, curl;
  std::vector<double> omega_scale, div_scale, curl_scale;  // S_i of the header
  std::vector<std::int64_t> count;
  std::size_t bounded = 0;  // particles at the Omega bound
};

DensityTwin density_twin(const Particles& p, const Boundary& b) {
  const std::size_t n = p.size();
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  const auto m = p.real(Field::mass);
  const auto h = p.real(Field::smoothing_length);
  DensityTwin t;
  for (auto* a : {&t.rho, &t.omega, &t.div, &t.curl, &t.omega_scale, &t.div_scale, &t.curl_scale})
    a->assign(n, 0.0);
  t.count.assign(n, 0);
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
      rho += m[j] * OwnWendlandC2::W(r, h[i]);
      const double dwdh = m[j] * OwnWendlandC2::dWdh(r, h[i]);
      drho_dh += dwdh;
      drho_dh_abs += std::abs(dwdh);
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
  return t;
}

// ---- the force twin -----------------------------------------------------------------------
struct ForceTwin {
  std::vector<Vec> a;
  std::vector<double> a_scale, du, du_scale, vsig;
  std::size_t pairs = 0;
};

// From the library's density-loop fields (checked by the density twin) and P, c.
ForceTwin force_twin(const Particles& p, const Boundary& b,
                     const sph::scene::ArtificialViscosityConfig& av,
                     const sph::scene::ArtificialConductivityConfig& ac) {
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
    return av.balsara ? sph::test::balsara_formula(dv[i], cv[i], cs[i], h[i]) : 1.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double Ai = P[i] / (om[i] * rho[i] * rho[i]);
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
      const double Aj = P[j] / (om[j] * rho[j] * rho[j]);
      const double dWi = OwnWendlandC2::dWdr(r, h[i]), dWj = OwnWendlandC2::dWdr(r, h[j]);
      Vec gi, gj, gm;
      for (int c = 0; c < 3; ++c) {
        gi[c] = dWi * d[c] / r;
        gj[c] = dWj * d[c] / r;
        gm[c] = 0.5 * (gi[c] + gj[c]);
      }
      const double w = dot(vij, d);
      const double rho_ij = 0.5 * (rho[i] + rho[j]);
      const double Pi =
          sph::test::monaghan_formula(w, r * r, 0.5 * (h[i] + h[j]), 0.5 * (cs[i] + cs[j]), rho_ij,
                                      av.alpha, av.beta, 0.5 * (balsara(i) + balsara(j)));
      for (int c = 0; c < 3; ++c) t.a[i][c] -= m[j] * (Ai * gi[c] + Aj * gj[c] + Pi * gm[c]);
      t.a_scale[i] +=
          m[j] * (std::abs(Ai) * norm(gi) + std::abs(Aj) * norm(gj) + std::abs(Pi) * norm(gm));
      const double cond = ac.alpha_u * sph::test::conductivity_formula(P[i], P[j], rho_ij) *
                          (u[i] - u[j]) / rho_ij * dot(d, gm) / r;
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
    p = make_set(c.periodic, c.n, c.eta, c.seed);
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
  const DensityTwin t = density_twin(p, boundary);
  // Worst |library - twin| / S_i per quantity (printed: the margin below the tolerance).
  double w_rho = 0, w_h = 0, w_om = 0, w_div = 0, w_curl = 0;
  std::size_t bad_n = 0;
  std::int64_t pairs = 0;
  double om_min = 1e300, om_max = 0, h_min = 1e300, h_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    w_rho = std::max(w_rho, std::abs(rho[i] - t.rho[i]) / t.rho[i]);
    w_h = std::max(w_h, std::abs(h[i] - hydro.eta * std::cbrt(m[i] / rho[i])) / h[i]);
    w_om = std::max(w_om, std::abs(om[i] - t.omega[i]) / t.omega_scale[i]);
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
  sph::physics::ForceConfig fc;
  fc.hydro = &hydro;
  fc.viscosity = &av;
  fc.conductivity = &ac;
  const auto stats = sph::physics::compute_hydro_forces(p, ns, fc);
  const ForceTwin t = force_twin(p, boundary, av, ac);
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
  std::cout << "worst |diff|/S: a " << w_a << ", du/dt " << w_du << ", v_sig " << w_vs << "\n";
  EXPECT_LE(w_a, sum_tol) << "acceleration";
  EXPECT_LE(w_du, sum_tol) << "du/dt";
  EXPECT_LE(w_vs, sum_tol) << "signal velocity";
  EXPECT_EQ(stats.pairs, t.pairs);
  // Newton's third law in the open set: sum_i m_i a_i = 0 (the pair force is antisymmetric),
  // to round-off of the sum of |m_i a_i| terms.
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

INSTANTIATE_TEST_SUITE_P(OpenAndPeriodic, HydroLoopsTwin,
                         ::testing::Values(Case{false, 400, 1.487, 21}, Case{true, 500, 1.2, 22}),
                         [](const auto& tp) {
                           return std::string(tp.param.periodic ? "periodic" : "open");
                         });

}  // namespace
