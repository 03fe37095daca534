// Sedov-Taylor blast (sph/analysis/exact/sedov) against VALIDATION.md and its own
// conservation laws.
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "sph/analysis/exact/sedov.hpp"
#include "sph/core/error.hpp"

namespace {

using sph::exact::SedovState;
using sph::exact::SedovTaylor;

double integrate(const std::function<double(double)>& f, double a, double b) {
  gsl_function fn;
  fn.function = [](double x, void* p) { return (*static_cast<std::function<double(double)>*>(p))(x); };
  fn.params = const_cast<std::function<double(double)>*>(&f);
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(200);
  double r = 0, err = 0;
  gsl_integration_qags(&fn, a, b, 0.0, 1e-11, 200, ws, &r, &err);
  gsl_integration_workspace_free(ws);
  return r;
}

TEST(ExactSedov, Xi0MatchesReference) {
  // VALIDATION.md (marked "check"): 1.15167 (gamma 5/3), 1.03278 (1.4); confirmed here and by
  // an independent mpmath evaluation (1.1516664, 1.0327775). Tolerance: half a unit in the 5th
  // decimal.
  EXPECT_NEAR(sph::exact::sedov_xi0(5.0 / 3.0), 1.15167, 5e-6);
  EXPECT_NEAR(sph::exact::sedov_xi0(1.4), 1.03278, 5e-6);
}

TEST(ExactSedov, ShockRadiusAndJump) {
  // VALIDATION.md: E = rho0 = 1, gamma 5/3: R(0.05) = 0.3475, R(0.1) = 0.4585 (4 decimals).
  const SedovTaylor s(5.0 / 3.0, 1.0, 1.0);
  EXPECT_NEAR(s.shock_radius(0.05), 0.3475, 5e-5);
  EXPECT_NEAR(s.shock_radius(0.1), 0.4585, 5e-5);
  EXPECT_DOUBLE_EQ(sph::exact::strong_shock_density_jump(5.0 / 3.0), 4.0);
  EXPECT_DOUBLE_EQ(s.post_shock(0.1).rho, 4.0);
  // Scaling with E and rho0: R ~ (E/rho0)^(1/5) (1e-14 relative).
  const SedovTaylor s2(5.0 / 3.0, 32.0, 1.0);
  EXPECT_NEAR(s2.shock_radius(0.1) / s.shock_radius(0.1), 2.0, 1e-14);
  EXPECT_NEAR(s.shock_speed(0.1), 0.4 * s.shock_radius(0.1) / 0.1, 1e-14);
}

TEST(ExactSedov, ProfileMeetsShockAndConservesMassAndEnergy) {
  for (double g : {1.4, 5.0 / 3.0, 1.2, 3.0}) {
    const double E = 2.0, rho0 = 3.0, t = 0.7;
    const SedovTaylor s(g, E, rho0);
    const double R = s.shock_radius(t);
    // Just inside the shock the profile equals the Rankine-Hugoniot state (1e-9 relative).
    const SedovState in = s.sample(R * (1 - 1e-12), t);
    const SedovState ps = s.post_shock(t);
    EXPECT_NEAR(in.rho / ps.rho, 1.0, 1e-9) << g;
    EXPECT_NEAR(in.u / ps.u, 1.0, 1e-9) << g;
    EXPECT_NEAR(in.p / ps.p, 1.0, 1e-9) << g;
    EXPECT_EQ(s.sample(1.01 * R, t).rho, rho0);
    // Mass: the shell holds all the swept-up gas, 4 pi/3 R^3 rho0 (1e-8; qags at 1e-11, the
    // profile is inverted by bisection to ~1e-15). This checks rho(lambda) independently of
    // the energy integral that fixed xi0.
    const double mass =
        integrate([&](double r) { return 4 * std::numbers::pi * r * r * s.sample(r, t).rho; }, 0,
                  R);
    EXPECT_NEAR(mass / (4.0 / 3.0 * std::numbers::pi * R * R * R * rho0), 1.0, 1e-8) << g;
    // Energy: kinetic + thermal equals E (1e-8).
    const double energy = integrate(
        [&](double r) {
          const SedovState q = s.sample(r, t);
          return 4 * std::numbers::pi * r * r * (0.5 * q.rho * q.u * q.u + q.p / (g - 1));
        },
        0, R);
    EXPECT_NEAR(energy / E, 1.0, 1e-8) << g;
    // Centre: rho -> 0, u -> 0, finite pressure below the post-shock one.
    const SedovState c = s.sample(0.0, t);
    EXPECT_EQ(c.rho, 0.0);
    EXPECT_EQ(c.u, 0.0);
    EXPECT_GT(c.p, 0.0);
    EXPECT_LT(c.p, ps.p);
    EXPECT_NEAR(s.sample(1e-6 * R, t).p / c.p, 1.0, 1e-6) << g;
  }
}

TEST(ExactSedov, RejectsBadInput) {
  EXPECT_THROW(sph::exact::sedov_xi0(1.0), sph::InputError);
  EXPECT_THROW(sph::exact::sedov_xi0(2.0), sph::InputError);
  EXPECT_THROW(SedovTaylor(1.4, -1.0, 1.0), sph::InputError);
  EXPECT_THROW(SedovTaylor(1.4, 1.0, 1.0).shock_radius(0.0), sph::InputError);
}

}  // namespace
