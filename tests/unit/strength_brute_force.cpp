// The strength stage (physics/strength/strength.hpp: tree walks, candidate lists, solid masks)
// against a direct all-pairs sum written here from the equations (issue 21), with corrected
// kernel gradients g~_i = C_i grad_i W_ij(h_i), g~_j = C_j grad_i W_ij(h_j) (Bonet & Lok 1999):
//   M_i    = sum_{j solid, r < H_i} (m_j/rho_i) (x_j - x_i) (x) grad_i W(h_i),  C_i = M_i^-T
//            where 1/sigma_min(M_i) <= 4, else C_i = I,
//   a_i   += sum_{j solid} m_j [S_i/(Omega_i rho_i^2) g~_i + S_j/(Omega_j rho_j^2) g~_j]
//            + m_j f_ij^4 (R_i + R_j) (grad_i W(h_i) + grad_i W(h_j))/2, R_i from the
//            kernel-smoothed stress sum_j V_j sigma_j W_ij(h_i) / sum_j V_j W_ij(h_i)
//   du_i  -= sum_{j solid} m_j f^4 v_ij . (R_i + R_j) grad W_mean / 2  (the stress's own
//            work, sum_j m_j v_ij . [S_i/(Omega_i rho_i^2) g~_i], is staged: below)
//   L_i    = sum_j (m_j/rho_i) (v_j - v_i) (x) g~_i
//   dS_i/dt = 2 G dev((L + L^T)/2) + W S - S W,  W = (L - L^T)/2,
//   v_sig,i = max(2 c_i', max_j c_i' + c_j' - 3 min(0, v_ij . r_hat)),
//            c_i' = k_i sqrt(c_i^2 + 4 G/(3 rho_i)), k_i = 1/sigma_min(M_i) where corrected, else
//            1,
// for solid i only, over solid j only (Gray, Monaghan & Swift 2001; Randles & Libersky 1996),
// with the test's own kernel (support/independent_sph.hpp), its own 3x3 inverse (the
// adjugate) and singular values by Eigen's SVD (the library takes M^T M's eigenvalues). Half
// the particles are a fluid that carries a random S too: it must be ignored.
//
// Tolerances: as the hydro twins (hydro_loops_brute_force.cpp), |library - twin| <= 1e-12 of
// the sum of the terms' absolute values (each term ~30 rounded operations, ~150 terms summed
// in different orders: round-off ~2e-14 of that sum). The stress rate goes through the
// inverse of M (its gain at most 4): 1e-10. The gains: the library's eigenvalues of M^T M
// against the SVD, 1e-10 relative in the signal velocity.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/eos/materials.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/strength/strength.hpp"
#include "sph/physics/strength/tensor.hpp"
#include "sph/scene/scene.hpp"
#include "support/independent_sph.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using sph::Field;
using sph::Particles;
using sph::test::OwnWendlandC2;

constexpr double kG = 3.0;  // shear modulus of material 1 (code units)

// A ball of n particles (number density ~ 1/r, so h varies), materials 1 (solid, x < 0.3) and
// 2 (fluid); velocities random or the linear field A x + b.
Particles make_ball(std::size_t n, std::uint64_t seed, const Matrix3d* A) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  Particles p(n);
  sph::test::require_hydro_fields(p);
  p.require(Field::material_id);
  p.require(Field::deviatoric_stress);
  p.require(Field::deviatoric_stress_rate);
  auto x = p.vec(Field::position);
  auto v = p.vec(Field::velocity);
  for (std::size_t i = 0; i < n; ++i) {
    Vector3d d;
    do d = Vector3d(s(rng), s(rng), s(rng));
    while (d.squaredNorm() > 1 || d.squaredNorm() < 1e-6);
    d *= std::sqrt(u(rng)) / d.norm();
    for (int c = 0; c < 3; ++c) x[c][i] = d(c);
    const Vector3d vel =
        A ? Vector3d(*A * d + Vector3d(0.1, -0.2, 0.3)) : Vector3d(s(rng), s(rng), s(rng));
    for (int c = 0; c < 3; ++c) v[c][i] = vel(c);
    p.integer(Field::material_id)[i] = d(0) < 0.3 ? 1 : 2;
    p.real(Field::mass)[i] = (0.5 + u(rng)) / static_cast<double>(n);
    p.real(Field::smoothing_length)[i] = 1.487 * std::cbrt(4.2 / static_cast<double>(n));
    p.real(Field::internal_energy)[i] = 1.0;
  }
  sph::sort_by_morton(p);
  return p;
}

sph::eos::Materials solid_and_fluid() {
  sph::eos::Materials m;
  m.configure(1,
              {{"eos", std::string("ideal_gas")},
               {"gamma", 5.0 / 3.0},
               {"shear_modulus", kG},
               {"yield_strength", 0.5}},
              "test");
  m.configure(2, {{"eos", std::string("ideal_gas")}, {"gamma", 5.0 / 3.0}}, "test");
  return m;
}

// Random fields the stage reads (P, c, S) and adds to (a, du, v_sig).
void fill_random(Particles& p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  const sph::physics::TensorSpans S(p, Field::deviatoric_stress);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.real(Field::pressure)[i] = s(rng);  // tension too: the artificial stress acts
    p.real(Field::sound_speed)[i] = 1 + u(rng);
    Matrix3d m;
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) m(a, b) = m(b, a) = s(rng);
    m.diagonal().array() -= m.trace() / 3;
    S.set(i, m);
    for (int c = 0; c < 3; ++c) p.vec(Field::acceleration)[c][i] = s(rng);
    p.real(Field::internal_energy_rate)[i] = s(rng);
    p.real(Field::signal_velocity)[i] = 0.5 * u(rng);
  }
}

// The ball with its densities (and the search the stage walks), then random fields.
struct Ball {
  Particles p;
  sph::scene::HydroConfig hydro;
  sph::tree::NeighbourSearch ns;
};
void set_up(Ball& b, std::uint64_t seed, const Matrix3d* A, std::uint64_t fill_seed) {
  b.p = make_ball(600, seed, A);
  sph::physics::compute_density(b.p, b.ns, b.hydro, 3);
  fill_random(b.p, fill_seed);
}

Matrix3d own_inverse(const Matrix3d& M) {
  Matrix3d adj;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      adj(r, c) = M(r1, c1) * M(r2, c2) - M(r1, c2) * M(r2, c1);
    }
  const double det = M(0, 0) * adj(0, 0) + M(0, 1) * adj(1, 0) + M(0, 2) * adj(2, 0);
  return adj / det;
}

struct Twin {
  std::vector<Vector3d> a, a_scale;
  std::vector<double> du, du_scale, vsig;
  std::vector<Matrix3d> rate;
  std::vector<bool> corrected;
};

// `work_in_rate`: the stress's own work in du (time bins) rather than staged.
Twin twin(const Particles& p, double art_eps, double eta, bool work_in_rate = false) {
  const std::size_t n = p.size();
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  const auto m = p.real(Field::mass);
  const auto h = p.real(Field::smoothing_length);
  const auto rho = p.real(Field::density);
  const auto P = p.real(Field::pressure);
  const auto c = p.real(Field::sound_speed);
  const auto om = p.real(Field::grad_h);
  const auto mat = p.integer(Field::material_id);
  auto S = [&](std::size_t i) {
    Matrix3d t;
    const auto q = [&](int k) { return p.component(Field::deviatoric_stress, k)[i]; };
    t << q(0), q(3), q(4), q(3), q(1), q(5), q(4), q(5), q(2);
    return t;
  };
  const double gam = OwnWendlandC2::gamma();
  // Gray et al. (2001), eqs. 26-28, of the kernel-smoothed stress sum_j V_j sigma_j W_ij(h_i)
  // / sum_j V_j W_ij(h_i) over the solids within H_i, i included.
  auto R = [&](std::size_t i) {
    Matrix3d sum = Matrix3d::Zero();
    double weight = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (mat[j] != 1) continue;
      const double r = Vector3d(x.x[i] - x.x[j], x.y[i] - x.y[j], x.z[i] - x.z[j]).norm();
      if (r >= gam * h[i]) continue;
      const double w = m[j] / rho[j] * OwnWendlandC2::W(r, h[i]);
      sum += w * (S(j) - P[j] * Matrix3d::Identity());
      weight += w;
    }
    const Matrix3d sigma = sum / weight;
    Eigen::SelfAdjointEigenSolver<Matrix3d> es(sigma);
    Matrix3d out = Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const double l = es.eigenvalues()(k);
      if (l > 0)
        out += -art_eps * l / (rho[i] * rho[i]) * es.eigenvectors().col(k) *
               es.eigenvectors().col(k).transpose();
    }
    return out;
  };
  Twin t;
  t.a.assign(n, Vector3d::Zero());
  t.a_scale.assign(n, Vector3d::Zero());
  t.du.assign(n, 0);
  t.du_scale.assign(n, 0);
  t.vsig.assign(n, 0);
  t.rate.assign(n, Matrix3d::Zero());
  t.corrected.assign(n, false);
  // Pass 1: each solid's correction and gain.
  std::vector<Matrix3d> C(n, Matrix3d::Identity());
  std::vector<double> gain(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (mat[i] != 1) continue;
    Matrix3d M = Matrix3d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || mat[j] != 1) continue;
      const Vector3d d(x.x[i] - x.x[j], x.y[i] - x.y[j], x.z[i] - x.z[j]);
      const double r = d.norm();
      if (r >= gam * h[i]) continue;
      M += m[j] / rho[i] * (-d) * (OwnWendlandC2::dWdr(r, h[i]) / r * d).transpose();
    }
    const double s_min = Eigen::JacobiSVD<Matrix3d>(M).singularValues()(2);
    if (s_min > 0 && 1 / s_min <= 4.0) {
      C[i] = own_inverse(M).transpose();
      gain[i] = std::max(1.0, 1 / s_min);
      t.corrected[i] = true;
    }
  }
  auto cL = [&](std::size_t i) { return gain[i] * std::sqrt(c[i] * c[i] + 4 * kG / (3 * rho[i])); };
  for (std::size_t i = 0; i < n; ++i) {
    if (mat[i] != 1) continue;
    t.vsig[i] = 2 * cL(i);
    Matrix3d L = Matrix3d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || mat[j] != 1) continue;
      const Vector3d d(x.x[i] - x.x[j], x.y[i] - x.y[j], x.z[i] - x.z[j]);
      const double r = d.norm();
      if (r >= gam * std::max(h[i], h[j])) continue;
      const Vector3d gi0 = OwnWendlandC2::dWdr(r, h[i]) / r * d;
      const Vector3d gj0 = OwnWendlandC2::dWdr(r, h[j]) / r * d;
      const Vector3d gi = C[i] * gi0, gj = C[j] * gj0;
      const Vector3d vij(v.x[i] - v.x[j], v.y[i] - v.y[j], v.z[i] - v.z[j]);
      const Matrix3d Si = S(i) / (om[i] * rho[i] * rho[i]);
      const Matrix3d Sj = S(j) / (om[j] * rho[j] * rho[j]);
      Vector3d f = Si * gi + Sj * gj;
      Vector3d fs = (Si.cwiseAbs() * gi.cwiseAbs()) + (Sj.cwiseAbs() * gj.cwiseAbs());
      double e = work_in_rate ? -vij.dot(Si * gi) : 0.0;
      double es = (vij.cwiseAbs().transpose() * Si.cwiseAbs() * gi.cwiseAbs()).value();
      if (art_eps > 0) {
        // f_ij = W(r)/W(dp) with dp = h/eta, each particle's own h, averaged.
        const double fi = OwnWendlandC2::W(r, h[i]) / OwnWendlandC2::W(h[i] / eta, h[i]);
        const double fj = OwnWendlandC2::W(r, h[j]) / OwnWendlandC2::W(h[j] / eta, h[j]);
        const double fn = std::pow(0.5 * (fi + fj), 4);
        const Vector3d fa = fn * ((R(i) + R(j)) * (0.5 * (gi0 + gj0)));
        f += fa;
        fs += fn * ((R(i).cwiseAbs() + R(j).cwiseAbs()) * (0.5 * (gi0 + gj0)).cwiseAbs());
        e -= 0.5 * vij.dot(fa);
        es += 0.5 * vij.cwiseAbs().dot(fa.cwiseAbs());
      }
      t.a[i] += m[j] * f;
      t.a_scale[i] += m[j] * fs;
      t.du[i] += m[j] * e;
      t.du_scale[i] += m[j] * es;
      L += m[j] / rho[i] * (-vij) * gi.transpose();
      t.vsig[i] = std::max(t.vsig[i], cL(i) + cL(j) - 3 * std::min(0.0, vij.dot(d) / r));
    }
    const Matrix3d eps = (L + L.transpose()) / 2, W = (L - L.transpose()) / 2;
    t.rate[i] = 2 * kG * (eps - eps.trace() / 3 * Matrix3d::Identity()) + W * S(i) - S(i) * W;
  }
  return t;
}

void check_against_twin(double art_eps, bool work_in_rate = false) {
  Ball b;
  set_up(b, 11, nullptr, 5);
  auto& [p, hydro, ns] = b;
  const Particles before = p;
  const sph::eos::Materials mats = solid_and_fluid();
  sph::physics::StrengthConfig cfg;
  cfg.artificial_stress = art_eps;
  const sph::physics::SolidMaterials solids(mats, {1, 2}, cfg, "test");
  std::vector<double> dt(p.size());
  const auto stats =
      sph::physics::compute_strength(p, ns, cfg, solids, hydro, 3, {}, dt, {}, !work_in_rate);
  const Twin t = twin(before, art_eps, hydro.eta, work_in_rate);
  std::size_t solid = 0, corrected = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto a0 = before.vec(Field::acceleration), a1 = std::as_const(p).vec(Field::acceleration);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(a1[c][i] - a0[c][i], t.a[i](c), 1e-12 * t.a_scale[i](c) + 1e-300)
          << "particle " << i << " component " << c;
    EXPECT_NEAR(
        p.real(Field::internal_energy_rate)[i] - before.real(Field::internal_energy_rate)[i],
        t.du[i], 1e-12 * t.du_scale[i] + 1e-300)
        << i;
    const double vs0 = before.real(Field::signal_velocity)[i];
    EXPECT_NEAR(p.real(Field::signal_velocity)[i], std::max(vs0, t.vsig[i]), 1e-10 * t.vsig[i]);
    const Matrix3d rate = sph::physics::TensorSpans(p, Field::deviatoric_stress_rate).get(i);
    EXPECT_LT((rate - t.rate[i]).norm(), 1e-10 * (t.rate[i].norm() + 1e-300)) << i;
    if (p.integer(Field::material_id)[i] == 1) {
      ++solid;
      corrected += t.corrected[i];
    } else {
      EXPECT_EQ(rate.norm(), 0.0);
      EXPECT_TRUE(std::isinf(dt[i]));
    }
  }
  // The set exercises both materials, corrected and plain gradients (surface particles).
  EXPECT_GT(solid, 150u);
  EXPECT_GT(corrected, solid / 2);
  EXPECT_LT(corrected, solid);
  EXPECT_EQ(stats.uncorrected, solid - corrected);
}

TEST(StrengthBruteForce, StressForceHeatingAndRateMatchDirectSums) {
  check_against_twin(0.0);
}

TEST(StrengthBruteForce, WithMonaghansArtificialStress) {
  check_against_twin(0.3);
}

TEST(StrengthBruteForce, WithTheStressWorkInTheRateAsTimeBinsHaveIt) {
  check_against_twin(0.3, /*work_in_rate=*/true);
}

TEST(StrengthBruteForce, LinearVelocityFieldGivesItsExactStrainAndRotationRates) {
  // v = A x + b and S = 0: wherever the gradient is corrected, dS/dt = 2 G dev(sym A) exactly
  // (to the round-off of M^-1: 1e-10 of |A| G); the rotation part acts on S = 0 and is tested
  // with S != 0 by the twin above.
  Matrix3d A;
  A << 0.3, -0.7, 0.2, 0.5, -0.1, 0.4, -0.6, 0.8, 0.2;
  Ball b;
  set_up(b, 13, &A, 5);
  auto& [p, hydro, ns] = b;
  for (int k = 0; k < 6; ++k)
    for (double& s : p.component(Field::deviatoric_stress, k)) s = 0;
  const sph::eos::Materials mats = solid_and_fluid();
  const sph::physics::StrengthConfig cfg;
  const sph::physics::SolidMaterials solids(mats, {1, 2}, cfg, "test");
  sph::physics::compute_strength(p, ns, cfg, solids, hydro, 3, {}, {});
  const Twin t = twin(p, 0.0, hydro.eta);
  const Matrix3d eps = (A + A.transpose()) / 2;
  const Matrix3d exact = 2 * kG * (eps - eps.trace() / 3 * Matrix3d::Identity());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!t.corrected[i]) continue;
    const Matrix3d rate = sph::physics::TensorSpans(p, Field::deviatoric_stress_rate).get(i);
    EXPECT_LT((rate - exact).norm(), 1e-10 * exact.norm()) << i;
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

TEST(StrengthBruteForce, ActiveMaskComputesOnlyTheMarkedAndBitForBit) {
  Ball b;
  set_up(b, 17, nullptr, 5);
  auto& [p, hydro, ns] = b;
  Particles q = p;
  const Particles initial = p;
  const sph::eos::Materials mats = solid_and_fluid();
  const sph::physics::StrengthConfig cfg;
  const sph::physics::SolidMaterials solids(mats, {1, 2}, cfg, "test");
  sph::physics::compute_strength(p, ns, cfg, solids, hydro, 3, {}, {});
  std::vector<std::uint8_t> active(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) active[i] = i % 3 == 0;
  sph::physics::compute_strength(q, ns, cfg, solids, hydro, 3, active, {});
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Particles& expected = active[i] ? p : initial;
    EXPECT_EQ(q.vec(Field::acceleration).x[i], expected.vec(Field::acceleration).x[i]) << i;
    EXPECT_EQ(q.real(Field::internal_energy_rate)[i],
              expected.real(Field::internal_energy_rate)[i]);
    for (int k = 0; k < 6; ++k)
      EXPECT_EQ(q.component(Field::deviatoric_stress_rate, k)[i],
                expected.component(Field::deviatoric_stress_rate, k)[i]);
  }
}

// S staged (core/fields.hpp): over a step dt_i from S_b (deviatoric_stress_half) with the
// half-step velocities at the step's middle, x_ij - (dt_i/2) v_ij (Hughes & Winget 1980):
//   M_i^mid, L_i^mid as above at the middle's separations (pairs within H_i at the step's
//   end and at its middle),  Q = (I - dt W/2)^-1 (I + dt W/2),
//   S_i = Q S_b Q^T + dt 2 G dev(eps_dot),  dS_i/dt = 2 G dev(eps_dot) + W S_b - S_b W,
// the work dt S_mid : L/(Omega rho) on u and u_half, and the force with the new S. Small S and
// velocities keep every particle inside its yield surface (Y = 0.5; checked), so the limit does not
// act. Tolerances as the rate's above.
TEST(StrengthBruteForce, StagedStressAdvancesFromTheStepBeginningWithHalfStepVelocities) {
  Ball b;
  set_up(b, 19, nullptr, 7);
  auto& [p, hydro, ns] = b;
  p.require(Field::velocity_half);
  p.require(Field::deviatoric_stress_half);
  p.require(Field::internal_energy_half);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> s(-1.0, 1.0);
  const sph::physics::TensorSpans S0(p, Field::deviatoric_stress_half);
  std::vector<double> dt(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    Matrix3d m;
    for (int a = 0; a < 3; ++a)
      for (int c = a; c < 3; ++c) m(a, c) = m(c, a) = 0.03 * s(rng);
    m.diagonal().array() -= m.trace() / 3;
    S0.set(i, m);
    for (int c = 0; c < 3; ++c) p.vec(Field::velocity_half)[c][i] = 0.1 * s(rng);
    dt[i] = 0.01 * static_cast<double>(1 + i % 3);
  }
  const Particles before = p;
  const sph::eos::Materials mats = solid_and_fluid();
  const sph::physics::StrengthConfig cfg;
  const sph::physics::SolidMaterials solids(mats, {1, 2}, cfg, "test");
  sph::physics::compute_strength(p, ns, cfg, solids, hydro, 3, {}, {}, dt);

  const std::size_t n = p.size();
  const auto x = before.vec(Field::position);
  const auto vh = before.vec(Field::velocity_half);
  const auto m = before.real(Field::mass);
  const auto h = before.real(Field::smoothing_length);
  const auto rho = before.real(Field::density);
  const auto mat = before.integer(Field::material_id);
  const double gam = OwnWendlandC2::gamma();
  Particles expected = before;
  const sph::physics::TensorSpans S_expected(expected, Field::deviatoric_stress);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (mat[i] != 1) continue;
    Matrix3d M = Matrix3d::Zero(), Lraw = Matrix3d::Zero();
    std::vector<std::pair<std::size_t, Vector3d>> mid;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || mat[j] != 1) continue;
      const Vector3d d(x.x[i] - x.x[j], x.y[i] - x.y[j], x.z[i] - x.z[j]);
      if (d.norm() >= gam * h[i]) continue;
      const Vector3d vij(vh.x[i] - vh.x[j], vh.y[i] - vh.y[j], vh.z[i] - vh.z[j]);
      const Vector3d dm = d - 0.5 * dt[i] * vij;
      const double r = dm.norm();
      if (r >= gam * h[i]) continue;
      const Vector3d g0 = OwnWendlandC2::dWdr(r, h[i]) / r * dm;
      M += m[j] / rho[i] * (-dm) * g0.transpose();
      mid.push_back({j, g0});
    }
    Matrix3d C = Matrix3d::Identity();
    const double s_min = Eigen::JacobiSVD<Matrix3d>(M).singularValues()(2);
    if (s_min > 0 && 1 / s_min <= 4.0) C = own_inverse(M).transpose();
    for (const auto& [j, g0] : mid) {
      const Vector3d vij(vh.x[i] - vh.x[j], vh.y[i] - vh.y[j], vh.z[i] - vh.z[j]);
      Lraw += m[j] / rho[i] * (-vij) * (C * g0).transpose();
    }
    const Matrix3d eps = (Lraw + Lraw.transpose()) / 2, W = (Lraw - Lraw.transpose()) / 2;
    const Matrix3d dev = eps - eps.trace() / 3 * Matrix3d::Identity();
    const Matrix3d I = Matrix3d::Identity();
    const Matrix3d Q = own_inverse(I - dt[i] / 2 * W) * (I + dt[i] / 2 * W);
    const Matrix3d Sb = S0.get(i);
    const Matrix3d S_new = Q * Sb * Q.transpose() + dt[i] * 2 * kG * dev;
    const Matrix3d rate = 2 * kG * dev + W * Sb - Sb * W;
    const Matrix3d dev_new = S_new - S_new.trace() / 3 * I;
    ASSERT_LT(std::sqrt(1.5 * (dev_new.array() * dev_new.array()).sum()), 0.5) << i;
    const Matrix3d got = sph::physics::TensorSpans(p, Field::deviatoric_stress).get(i);
    const Matrix3d got_rate = sph::physics::TensorSpans(p, Field::deviatoric_stress_rate).get(i);
    EXPECT_LT((got - S_new).norm(), 1e-10 * (S_new.norm() + Sb.norm())) << i;
    EXPECT_LT((got_rate - rate).norm(), 1e-10 * (rate.norm() + 1e-300)) << i;
    // The work over the step, dt (S_b + S)/2 : L / (Omega rho), on u and its half-step copy.
    const double work = dt[i] * (0.5 * (Sb + S_new)).cwiseProduct(Lraw).sum() /
                        (before.real(Field::grad_h)[i] * rho[i]);
    const double work_scale =
        dt[i] * (0.5 * (Sb.cwiseAbs() + S_new.cwiseAbs())).cwiseProduct(Lraw.cwiseAbs()).sum() /
        (before.real(Field::grad_h)[i] * rho[i]);
    EXPECT_NEAR(p.real(Field::internal_energy)[i] - before.real(Field::internal_energy)[i], work,
                1e-10 * work_scale)
        << i;
    EXPECT_NEAR(
        p.real(Field::internal_energy_half)[i] - before.real(Field::internal_energy_half)[i], work,
        1e-10 * work_scale)
        << i;
    S_expected.set(i, S_new);
    ++checked;
  }
  EXPECT_GT(checked, 150u);
  // The force, the work and the signal speed of the new S (the twin's own sums).
  const Twin t = twin(expected, 0.0, hydro.eta);
  for (std::size_t i = 0; i < n; ++i) {
    const auto a0 = before.vec(Field::acceleration), a1 = std::as_const(p).vec(Field::acceleration);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(a1[c][i] - a0[c][i], t.a[i](c), 1e-10 * t.a_scale[i](c) + 1e-300)
          << "particle " << i << " component " << c;
  }
}

}  // namespace
