// Self-gravity (sph/gravity/gravity.hpp) against direct summation and analytic values.
// Units G = M = R = 1 (the solver is unit-agnostic; config.G = 1).
// Tolerances and their sources:
//  - RMS relative acceleration error <= 1e-3 at the default theta with quadrupoles (issue 4's
//    requirement), on a uniform sphere, a Plummer sphere and two separated bodies (N = 1e4);
//    the error must fall monotonically as theta falls (0.9 > 0.7 > 0.5 > 0.3).
//  - Potential energy of a uniform sphere of 1e4 random particles within 1% of -3/5 G M^2/R
//    (issue 4). Expected discreteness: E = -3/5 (1 - 1/N) and a random-sampling scatter of
//    about 0.2 % (one sigma, U-statistic estimate), so 1 % is a > 4 sigma bound.
//  - Momentum: |sum m_i a_i| / sum m_i |a_i| <= 1e-4 for the tree at the default theta (the
//    tree's forces are not pairwise antisymmetric; measured ~1e-5, bound with margin), and
//    <= 1e-13 for direct summation (antisymmetric pair forces: round-off).
//  - Phantom's test (VALIDATION.md): 1000 random particles in the unit sphere, theta 0.5:
//    tree against direct within 1e-2 per component (relative to |a_direct|); potential energy
//    within 3.6e-2 of -3/5.
#include "sph/gravity/gravity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "support/gravity_bodies.hpp"

namespace {

using sph::Field;
using sph::Particles;
using namespace sph::gravity;
using namespace sph::test::gravity_bodies;

class TreeAccuracy : public ::testing::TestWithParam<Body> {};

TEST_P(TreeAccuracy, RmsErrorBelow1e3AtDefaultThetaAndFallsWithTheta) {
  const Particles p = make(GetParam(), 10000, 1 + static_cast<std::uint64_t>(GetParam()));
  GravityConfig cfg = unit_config();
  cfg.mode = GravityMode::direct;
  const Solution ref = solve(p, cfg);
  EXPECT_LT(momentum_ratio(p, ref), 1e-13);

  cfg.mode = GravityMode::tree;
  const Solution def = solve(p, cfg);
  const double err_default = rms_relative_error(def, ref);
  const auto [emax, emed] = max_median_error(def, ref);
  std::printf(
      "default theta %.2f: RMS rel. error %.3e (max %.2e, median %.2e), momentum %.2e, "
      "E_pot %.6f (direct %.6f)\n",
      cfg.theta, err_default, emax, emed, momentum_ratio(p, def), def.res.potential_energy,
      ref.res.potential_energy);
  EXPECT_LE(err_default, 1e-3);
  EXPECT_LE(momentum_ratio(p, def), 1e-4);
  EXPECT_NEAR(def.res.potential_energy, ref.res.potential_energy,
              1e-4 * std::abs(ref.res.potential_energy));

  double previous = 0;
  for (const double theta : {0.3, 0.5, 0.7, 0.9}) {
    cfg.theta = theta;
    const Solution t = solve(p, cfg);
    const double e = rms_relative_error(t, ref);
    std::printf(
        "theta %.1f: RMS rel. error %.3e, interactions/particle: %.0f direct + %.0f "
        "multipole\n",
        theta, e, static_cast<double>(t.res.particle_interactions) / 1e4,
        static_cast<double>(t.res.multipole_interactions) / 1e4);
    EXPECT_GT(e, previous) << "error does not fall with theta at theta = " << theta;
    previous = e;
  }
}

INSTANTIATE_TEST_SUITE_P(Bodies, TreeAccuracy,
                         ::testing::Values(Body::uniform, Body::plummer, Body::two_bodies));

TEST(Gravity, UniformSpherePotentialEnergy) {
  const Particles p = make(Body::uniform, 10000, 21);
  GravityConfig cfg = unit_config();
  cfg.softening = SofteningKind::fixed;
  cfg.epsilon = 1e-3;  // small against the mean spacing (~0.075): softening bias negligible
  const Solution t = solve(p, cfg);
  const double expect = -0.6;  // -3/5 G M^2 / R
  std::printf("E_pot = %.6f, expected %.6f (-3/5 (1-1/N) = %.6f)\n", t.res.potential_energy, expect,
              expect * (1 - 1e-4));
  EXPECT_NEAR(t.res.potential_energy, expect, 0.01 * std::abs(expect));
  // The potential is specific, negative, and E = 1/2 sum m Phi.
  double e = 0;
  const auto m = p.real(Field::mass);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LT(t.pot[i], 0.0);
    e += 0.5 * m[i] * t.pot[i];
  }
  EXPECT_NEAR(e, t.res.potential_energy, 1e-12);
}

TEST(Gravity, PhantomTest1000ParticlesTheta05) {
  const Particles p = make(Body::uniform, 1000, 31);
  GravityConfig cfg = unit_config();
  cfg.theta = 0.5;
  cfg.softening = SofteningKind::cubic_spline;
  const Solution t = solve(p, cfg);
  cfg.mode = GravityMode::direct;
  const Solution ref = solve(p, cfg);
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double a =
        std::sqrt(ref.ax[i] * ref.ax[i] + ref.ay[i] * ref.ay[i] + ref.az[i] * ref.az[i]);
    worst = std::max({worst, std::abs(t.ax[i] - ref.ax[i]) / a, std::abs(t.ay[i] - ref.ay[i]) / a,
                      std::abs(t.az[i] - ref.az[i]) / a});
  }
  std::printf("Phantom test: worst component error %.2e, E_pot %.4f\n", worst,
              t.res.potential_energy);
  EXPECT_LT(worst, 1e-2);
  EXPECT_NEAR(t.res.potential_energy, -0.6, 3.6e-2 * 0.6);
}

// The relative criterion (Springel 2005, eq. 18) with the previous accelerations: at
// alpha = 1e-4 the error stays at or below the geometric default's bound.
TEST(Gravity, RelativeCriterionControlsTheError) {
  const Particles p = make(Body::plummer, 10000, 41);
  GravityConfig cfg = unit_config();
  cfg.mode = GravityMode::direct;
  const Solution ref = solve(p, cfg);
  cfg.mode = GravityMode::tree;
  cfg.theta = 0.9;
  const Solution loose = solve(p, cfg);
  double previous = 1.0;
  for (const double alpha : {1e-2, 1e-3, 1e-4}) {
    cfg.relative_alpha = alpha;
    const Solution t = solve(p, cfg, sph::ConstVec3Span{ref.ax, ref.ay, ref.az});
    const double e = rms_relative_error(t, ref);
    std::printf("theta 0.9 + relative alpha %.0e: RMS rel. error %.3e (geometric only %.3e)\n",
                alpha, e, rms_relative_error(loose, ref));
    EXPECT_LT(e, previous);
    previous = e;
  }
  EXPECT_LE(previous, 1e-3);
}

TEST(Gravity, TimeStepCriterion) {
  GravityConfig cfg = unit_config();
  cfg.softening = SofteningKind::fixed;
  cfg.epsilon = 0.01;
  std::vector<double> ax{0.0, 3.0}, ay{0.0, 4.0}, az{0.0, 0.0};
  // dt = sqrt(2 eta eps / |a|) = sqrt(2 * 0.025 * 0.01 / 5)
  EXPECT_DOUBLE_EQ(gravity_time_step(sph::ConstVec3Span{ax, ay, az}, {}, cfg),
                   std::sqrt(2 * 0.025 * 0.01 / 5.0));
}

}  // namespace
