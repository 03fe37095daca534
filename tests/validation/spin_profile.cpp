// Spinning bodies (spin_profile.hpp) against truth: the Maclaurin spheroid for a uniform body
// (exact for the method, see spin_profile.cpp), the n = 1 polytrope's Love number, the
// spherical profile at vanishing spin, and Clairaut's first-order relation between J2,
// flattening and spin for a layered body.
#include "sph/icgen/spin_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/core/root.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/profile_materials.hpp"
#include "sph/icgen/spin_body.hpp"

namespace {

using namespace sph::icgen;
namespace constants = sph::constants;

/// Maclaurin's relation q(e) = Omega^2 / (pi G rho) (Chandrasekhar 1969, ch. 5, eq. 3).
double maclaurin_q(double e) {
  const double e2 = e * e, r = std::sqrt(1 - e2);
  return 2 * r * (3 - 2 * e2) * std::asin(e) / (e2 * e) - 6 * (1 - e2) / e2;
}

/// `spec` (whose spherical profile is `sphere`) spinning with a period of `seconds`.
SpinProfile spinning(const ProfileSpec& spec, const Profile& sphere, double seconds) {
  SpinOptions o;
  o.period = seconds;
  return solve_spin_profile(spec, sphere, o);
}

ProfileSpec uniform_body(double rho) {
  ProfileSpec spec;
  spec.layers = {ProfileLayer{incompressible_eos(rho), 1.0, Thermal{}}};
  spec.mass = 1e21;
  spec.rows = 400;
  return spec;
}

ProfileSpec earth_iron_granite() {
  ProfileSpec spec;
  spec.layers = {ProfileLayer{builtin_layer_eos(100, "iron"), 0.3, Thermal{}},
                 ProfileLayer{builtin_layer_eos(101, "granite"), 0.7, Thermal{}}};
  spec.mass = constants::earth_mass;
  return spec;
}

TEST(SpinProfile, UniformBodyIsTheMaclaurinSpheroid) {
  // The bound is 1% in the eccentricity; the method represents a Maclaurin spheroid
  // exactly, so the eccentricity is held to 1e-6 (the iteration stops at 1e-11 of the
  // potential; measured 1e-9 to 1e-8).
  const double rho = 3000;
  const ProfileSpec spec = uniform_body(rho);
  const Profile sphere = solve_profile(spec);
  for (double e_true : {0.2, 0.4, 0.6, 0.8}) {
    const double q = maclaurin_q(e_true);
    const double period =
        2 * constants::pi / std::sqrt(q * constants::pi * spec.gravitational_constant * rho);
    const SpinProfile sp = spinning(spec, sphere, period);
    const double e = std::sqrt(1 - std::pow(sp.polar_radius / sp.equatorial_radius, 2));
    EXPECT_NEAR(e / e_true, 1.0, 1e-6) << "q = " << q;
    // Volume (and mass) of the uniform body unchanged: a^2 c = R^3.
    EXPECT_NEAR(
        sp.equatorial_radius * sp.equatorial_radius * sp.polar_radius / std::pow(sphere.radius, 3),
        1.0, 1e-9);
    // J2 of a homogeneous spheroid: (a^2 - c^2) / (5 a^2) = e^2 / 5.
    EXPECT_NEAR(sp.J2, e_true * e_true / 5, 1e-6 * e_true * e_true);
  }
}

TEST(SpinProfile, VanishingSpinGivesTheSphericalProfile) {
  // Period 1e6 h: q ~ 1e-12. The homogeneous shells reproduce the spherical ODE solution to
  // their second-order discretisation error, ~ (dr/R)^2 ~ 1e-6 on 1000 rows (measured
  // 3.6e-7 to 1.1e-6).
  const ProfileSpec spec = earth_iron_granite();
  const Profile sphere = solve_profile(spec);
  const double period = 1e6 * 3600;
  const SpinProfile sp = spinning(spec, sphere, period);
  EXPECT_NEAR(sp.equivalent.radius / sphere.radius, 1.0, 3e-6);
  EXPECT_NEAR(sp.equivalent.layer_radii[0] / sphere.layer_radii[0], 1.0, 3e-6);
  EXPECT_NEAR(sp.equivalent.P_center / sphere.P_center, 1.0, 3e-6);
  EXPECT_NEAR(sp.equivalent.rho_center / sphere.rho_center, 1.0, 3e-6);
  EXPECT_NEAR(sp.equivalent.moment_of_inertia_factor / sphere.moment_of_inertia_factor, 1.0, 3e-6);
  EXPECT_LT(sp.flattening, 1e-9);
}

TEST(SpinProfile, SlowlyRotatingPolytropeHasItsLoveNumber) {
  // A centrally condensed body with a known answer: the n = 1 polytrope, whose fluid Love number
  // is k2 = 15 / pi^2 - 1 = 0.51982 (Chandrasekhar 1933; the n = 1 Lane-Emden solution is
  // sin(x)/x). To first order in m = Omega^2 a^3 / (G M): J2 = k2 m / 3 and f = (1 + k2) m / 2
  // (Murray & Dermott 1999, sec. 4.5). At m = 2e-4 the second-order terms are ~m: bound 2e-3
  // (measured 2.5e-4 in f / m, 9e-4 in J2 / m, from the spheroid shells and 1600 rows).
  ProfileSpec spec;
  spec.layers = {ProfileLayer{polytrope_eos(1e5, 1.0), 1.0, Thermal{}}};
  spec.mass = 1e24;
  spec.surface_pressure = 1e-2;
  spec.rows = 1600;
  const Profile sphere = solve_profile(spec);
  const double period = 5000 * 3600.0;
  const SpinProfile sp = spinning(spec, sphere, period);
  const double Omega = 2 * constants::pi / period, a = sp.equatorial_radius;
  const double m = Omega * Omega * a * a * a / (spec.gravitational_constant * *spec.mass);
  const double k2 = 15 / (constants::pi * constants::pi) - 1;
  EXPECT_NEAR(sp.flattening / m, (1 + k2) / 2, 2e-3 * (1 + k2) / 2);
  EXPECT_NEAR(sp.J2 / m, k2 / 3, 2e-3 * k2 / 3);
}

TEST(SpinProfile, LayeredEarthFollowsClairautAndKeepsItsMass) {
  // Clairaut's theorem to first order in the flattening (Jeffreys 1970; Murray & Dermott
  // 1999, eq. 4.51): J2 = (2 f - m) / 3, m = Omega^2 a^3 / (G M), for any density profile.
  // The neglected terms are O(f^2) against J2 ~ f: a relative bound of 3 f.
  const ProfileSpec spec = earth_iron_granite();
  const Profile sphere = solve_profile(spec);
  for (double hours : {24.0, 10.0}) {
    const double period = hours * 3600;
    const SpinProfile sp = spinning(spec, sphere, period);
    const double Omega = 2 * constants::pi / period, a = sp.equatorial_radius;
    const double m = Omega * Omega * a * a * a / (spec.gravitational_constant * *spec.mass);
    const double clairaut = (2 * sp.flattening - m) / 3;
    EXPECT_NEAR(sp.J2 / clairaut, 1.0, 3 * sp.flattening) << hours << " h";
    // Lagrangian shells: mass and the core's fraction exact.
    EXPECT_DOUBLE_EQ(sp.equivalent.points.back().m, *spec.mass);
    double m_core = 0;
    for (const auto& p : sp.equivalent.points)
      if (p.layer == 0) m_core = std::max(m_core, p.m);
    EXPECT_NEAR(m_core / *spec.mass, 0.3, 1e-12);
    // Every layer boundary and the surface flattened, the surface more than the core
    // (Clairaut: flattening grows outward in a centrally condensed body).
    const double f_core = 1 - sp.layer_polar_radii[0] / sp.layer_equatorial_radii[0];
    EXPECT_GT(f_core, 0.0);
    EXPECT_GT(sp.flattening, f_core);
    EXPECT_LT(sp.potential_mismatch, 1e-10);
    // Spin lowers the central pressure (centrifugal support).
    EXPECT_LT(sp.equivalent.P_center, sphere.P_center);
    EXPECT_NEAR(sp.angular_momentum, sp.polar_moment_of_inertia * Omega,
                1e-12 * sp.angular_momentum);
  }
}

TEST(SpinProfile, SpinFasterThanTheBodyCanHoldIsRefused) {
  const ProfileSpec spec = earth_iron_granite();
  const Profile sphere = solve_profile(spec);
  try {
    // 1 h: the equator of an Earth-mass body would orbit at ~1.4 h.
    (void)spinning(spec, sphere, 1.0 * 3600);
    FAIL() << "a 1 h Earth was accepted";
  } catch (const sph::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--spin-period"), std::string::npos) << e.what();
  } catch (const sph::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("can hold"), std::string::npos) << e.what();
  }
}

TEST(SpinProfile, SpheroidPotentialAgainstThePointMassAndTheSphere) {
  // Outside a spheroid far away: -M/r (G = rho = 1, M = 4 pi a^2 c / 3) to O((a/r)^2 e^2).
  const double a = 2, c = 1.2, M = 4 * constants::pi / 3 * a * a * c;
  EXPECT_NEAR(spheroid_potential(a, c, 1e4, 0) / (-M / 1e4), 1.0, 1e-7);
  EXPECT_NEAR(spheroid_potential(a, c, 0, 1e4) / (-M / 1e4), 1.0, 1e-7);
  // A sphere (a = c) inside and outside, through the series branch.
  const double R = 1.5, Ms = 4 * constants::pi / 3 * R * R * R;
  EXPECT_NEAR(spheroid_potential(R, R, 0.5, 0.3), -2 * constants::pi * (R * R - (0.25 + 0.09) / 3),
              1e-12);
  EXPECT_NEAR(spheroid_potential(R, R, 2.0, 1.0), -Ms / std::sqrt(5.0), 1e-12);
  // Continuity across the surface and between the series and closed forms (x = 0.1).
  const double c2 = a / std::sqrt(1.01);  // k / c = 0.1 exactly at the surface
  const double in = spheroid_potential(a, c2 * (1 + 1e-9), a, 0);
  const double out = spheroid_potential(a, c2 * (1 - 1e-9), a, 0);
  EXPECT_NEAR(in, out, 1e-7 * std::abs(in));
}

TEST(SpinProfile, PlacedParticlesCarryTheProfilesFigure) {
  // icgen body's placement (spin_body.hpp) against the profile's figure, computed here from
  // its rows: the moment flattening 1 - sqrt(int z^2 dm / (int R^2 dm / 2)) of nested
  // homogeneous shells between consecutive level spheroids (int z^2 dV = 4 pi a^2 c^3 / 15,
  // int R^2 dV = 8 pi a^4 c / 15 per spheroid). Bound 1% (measured 0.3% at 5000 particles:
  // SEA's shells are one spacing thick); the plain stretch without the latitude redistribution
  // gave 10% too little. And the angular momentum C Omega within 1% (measured 0.1%).
  const ProfileSpec spec = earth_iron_granite();
  const Profile sphere = solve_profile(spec);
  const double period = 5 * 3600.0;
  const SpinProfile sp = spinning(spec, sphere, period);
  const auto& pts = sp.equivalent.points;
  double Iz = 0, IR = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (!(pts[i].r > pts[i - 1].r)) continue;
    const double a1 = sp.equatorial[i], c1 = sp.polar[i];
    const double a0 = sp.equatorial[i - 1], c0 = sp.polar[i - 1];
    const double V1 = a1 * a1 * c1, V0 = a0 * a0 * c0;
    const double rho = (pts[i].m - pts[i - 1].m) / (V1 - V0);  // per unit a^2 c
    Iz += rho * (V1 * c1 * c1 - V0 * c0 * c0);
    IR += rho * 2 * (V1 * a1 * a1 - V0 * a0 * a0);
  }
  const double f_profile = 1 - std::sqrt(Iz / (IR / 2));
  const BodyLayout layout = plan_body_shells(sp.equivalent, 5000);
  BodyOptions bo;
  bo.particles = 5000;
  sph::Particles body = place_body(sp.equivalent, layout, bo);
  spin_up_body(body, sp);
  const auto x = body.vec(sph::Field::position), v = body.vec(sph::Field::velocity);
  const auto m = body.real(sph::Field::mass);
  double z2 = 0, R2 = 0, L = 0;
  for (std::size_t i = 0; i < body.size(); ++i) {
    z2 += m[i] * x.z[i] * x.z[i];
    R2 += m[i] * (x.x[i] * x.x[i] + x.y[i] * x.y[i]);
    L += m[i] * (x.x[i] * v.y[i] - x.y[i] * v.x[i]);
  }
  const double f_placed = 1 - std::sqrt(z2 / (R2 / 2));
  EXPECT_NEAR(f_placed / f_profile, 1.0, 0.01) << f_placed << " against " << f_profile;
  EXPECT_NEAR(L / sp.angular_momentum, 1.0, 0.01);
}

}  // namespace
