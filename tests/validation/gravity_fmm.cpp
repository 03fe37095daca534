// The fast multipole method (GravityMode::fmm, sph/gravity/fmm.hpp) against direct summation,
// on the bodies of tests/validation/gravity.cpp (N = 1e4, G = M = R = 1, kernel softening).
// Tolerances and their sources:
//  - at the default order 4 and theta 0.5, the RMS relative acceleration error no worse than
//    the tree's bound at its default (1e-3, issue 4), on all three bodies;
//  - the error falls with the order at theta 0.5 (2 > 3 > 4 > 5 > 6) and with theta at order
//    4 (0.8 > 0.65 > 0.5 > 0.35): the convergence the expansion promises (theta^P);
//  - momentum: the cell-cell interactions are mutual and antisymmetric (expansion.hpp), so
//    |sum m a| / sum m |a| stays at round-off, <= 1e-12 (the tree's is ~1e-5: its bound 1e-4);
//  - the potential energy within 1e-4 relative of direct summation (the tree's bound);
//  - with the grad-h softening terms, the same error bound against direct summation with them;
//  - the adaptive criterion: the RMS error below the accuracy asked for (1e-3, 1e-4);
//  - results independent of the thread count, bit for bit (the walk's calls are fixed, each cell
//    sums its list in walk order), and so the tree's and direct summation's, potential energy
//    included.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "support/gravity_bodies.hpp"

namespace {

using namespace sph::test::gravity_bodies;

class FmmAccuracy : public ::testing::TestWithParam<Body> {};

TEST_P(FmmAccuracy, ErrorBoundedAndFallsWithOrderAndTheta) {
  const Particles p = make(GetParam(), 10000, 1 + static_cast<std::uint64_t>(GetParam()));
  GravityConfig cfg = unit_config();
  cfg.mode = GravityMode::direct;
  const Solution ref = solve(p, cfg);
  cfg.mode = GravityMode::fmm;
  const Solution def = solve(p, cfg);
  const double e_def = rms_relative_error(def, ref);
  const auto [emax, emed] = max_median_error(def, ref);
  std::printf(
      "fmm order %d theta %.2f: RMS rel. error %.3e (max %.2e, median %.2e), momentum "
      "%.2e, E_pot %.8f (direct %.8f), %.1f cell pairs/particle\n",
      cfg.order, cfg.theta, e_def, emax, emed, momentum_ratio(p, def), def.res.potential_energy,
      ref.res.potential_energy, static_cast<double>(def.res.multipole_interactions) / 1e4);
  EXPECT_LE(e_def, 1e-3);
  EXPECT_LE(momentum_ratio(p, def), 1e-12);
  EXPECT_NEAR(def.res.potential_energy, ref.res.potential_energy,
              1e-4 * std::abs(ref.res.potential_energy));

  double previous = 1.0;
  for (int order = 2; order <= 6; ++order) {
    cfg.order = order;
    const Solution s = solve(p, cfg);
    const double e = rms_relative_error(s, ref);
    std::printf("  order %d, theta 0.5: RMS rel. error %.3e, momentum %.2e\n", order, e,
                momentum_ratio(p, s));
    EXPECT_LT(e, previous) << "error does not fall with the order at order " << order;
    EXPECT_LE(momentum_ratio(p, s), 1e-12) << "order " << order;
    previous = e;
  }
  cfg.order = 4;
  previous = 0.0;
  for (const double theta : {0.35, 0.5, 0.65, 0.8}) {
    cfg.theta = theta;
    const Solution s = solve(p, cfg);
    const double e = rms_relative_error(s, ref);
    std::printf(
        "  order 4, theta %.2f: RMS rel. error %.3e, %.1f cell pairs and %.0f particle "
        "pairs per particle\n",
        theta, e, static_cast<double>(s.res.multipole_interactions) / 1e4,
        static_cast<double>(s.res.particle_interactions) / 1e4);
    EXPECT_GT(e, previous) << "error does not grow with theta at theta = " << theta;
    previous = e;
  }
}

INSTANTIATE_TEST_SUITE_P(Bodies, FmmAccuracy,
                         ::testing::Values(Body::uniform, Body::plummer, Body::two_bodies));

// SWIFT's adaptive criterion (fmm.hpp) with the exact accelerations as the previous ones and a
// loose geometric cap (theta 0.8): the error must follow the accuracy asked for, RMS below it
// at 1e-3 and 1e-4 on every body (the estimate bounds each interaction's error relative to
// the sink's smallest |a|; the errors of many interactions partly cancel).
TEST_P(FmmAccuracy, AccuracyCriterionControlsTheError) {
  const Particles p = make(GetParam(), 10000, 5 + static_cast<std::uint64_t>(GetParam()));
  GravityConfig cfg = unit_config();
  cfg.mode = GravityMode::direct;
  const Solution ref = solve(p, cfg);
  cfg.mode = GravityMode::fmm;
  cfg.theta = 0.8;
  const Solution loose = solve(p, cfg);
  double previous = 1.0;
  for (const double accuracy : {1e-2, 1e-3, 1e-4}) {
    cfg.accuracy = accuracy;
    const Solution s = solve(p, cfg, sph::ConstVec3Span{ref.ax, ref.ay, ref.az});
    const double e = rms_relative_error(s, ref);
    const auto [emax, emed] = max_median_error(s, ref);
    std::printf(
        "  accuracy %.0e (theta cap 0.8): RMS rel. error %.3e, max %.2e, %.1f cell pairs "
        "and %.0f particle pairs per particle (geometric only: %.3e)\n",
        accuracy, e, emax, static_cast<double>(s.res.multipole_interactions) / 1e4,
        static_cast<double>(s.res.particle_interactions) / 1e4, rms_relative_error(loose, ref));
    EXPECT_LT(e, previous) << "accuracy " << accuracy;
    if (accuracy <= 1e-3) {
      EXPECT_LE(e, accuracy) << "accuracy " << accuracy;
    }
    EXPECT_LE(momentum_ratio(p, s), 1e-12);
    previous = e;
  }
}

// The grad-h softening terms live in the near field, which the fmm shares with the tree: the
// same bound against direct summation with the terms (Omega and rho of a smooth field).
TEST(Fmm, GradHTermsAgainstDirect) {
  const Particles p = make(Body::plummer, 6000, 17);
  const std::size_t n = p.size();
  std::vector<double> omega(n), rho(n);
  const auto x = p.vec(Field::position);
  const auto m = p.real(Field::mass);
  const auto h = p.real(Field::smoothing_length);
  for (std::size_t i = 0; i < n; ++i) {
    omega[i] = 0.95 + 0.05 * std::sin(3 * x.x[i]);
    rho[i] = m[i] * std::pow(1.487 / h[i], 3);
  }
  GradHTerms gh;
  gh.omega = omega;
  gh.density = rho;
  auto run = [&](GravityMode mode) {
    GravityConfig cfg = unit_config();
    cfg.mode = mode;
    Solution s;
    s.ax.resize(n), s.ay.resize(n), s.az.resize(n), s.pot.resize(n);
    s.res = compute_gravity(x, m, h, cfg, sph::Vec3Span{s.ax, s.ay, s.az}, s.pot, {}, gh);
    return s;
  };
  const Solution ref = run(GravityMode::direct), f = run(GravityMode::fmm);
  const double e = rms_relative_error(f, ref);
  std::printf("grad-h terms: fmm RMS rel. error %.3e, momentum %.2e\n", e, momentum_ratio(p, f));
  EXPECT_LE(e, 1e-3);
  EXPECT_LE(momentum_ratio(p, f), 1e-12);
}

// Every solver's accelerations, potentials and potential energy, bit for bit on 1 and 2+
// threads (the energy is summed in particle order, not by an OpenMP reduction).
TEST(Fmm, IndependentOfTheThreadCount) {
  const Particles p = make(Body::two_bodies, 8000, 23);
  for (const GravityMode mode : {GravityMode::fmm, GravityMode::tree, GravityMode::direct}) {
    GravityConfig cfg = unit_config();
    cfg.mode = mode;
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const Solution one = solve(p, cfg);
    omp_set_num_threads(std::max(2, threads));
    const Solution many = solve(p, cfg);
    omp_set_num_threads(threads);
    const std::size_t bytes = one.ax.size() * sizeof(double);
    const std::string what = describe(cfg);
    EXPECT_EQ(std::memcmp(one.ax.data(), many.ax.data(), bytes), 0) << what;
    EXPECT_EQ(std::memcmp(one.ay.data(), many.ay.data(), bytes), 0) << what;
    EXPECT_EQ(std::memcmp(one.az.data(), many.az.data(), bytes), 0) << what;
    EXPECT_EQ(std::memcmp(one.pot.data(), many.pot.data(), bytes), 0) << what;
    EXPECT_EQ(one.res.potential_energy, many.res.potential_energy) << what;
  }
}

TEST(Fmm, RejectsWhatItCannotDo) {
  const Particles p = make(Body::uniform, 100, 3);
  GravityConfig cfg = unit_config();
  cfg.mode = GravityMode::fmm;
  cfg.order = 7;
  EXPECT_THROW(solve(p, cfg), sph::InputError);
  cfg.order = 4;
  cfg.theta = 1.0;
  EXPECT_THROW(solve(p, cfg), sph::InputError);
  cfg.theta = 0.5;
  cfg.relative_alpha = 1e-3;  // the tree's criterion
  EXPECT_THROW(solve(p, cfg), sph::InputError);
  cfg.relative_alpha = 0;
  cfg.mode = GravityMode::tree;
  cfg.accuracy = 1e-3;  // the fmm's criterion
  EXPECT_THROW(solve(p, cfg), sph::InputError);
}

}  // namespace
