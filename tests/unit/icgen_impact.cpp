// icgen impact: the set-up traced back from contact, checked by integrating the two-body
// problem forward (GSL rk8pd, relative accuracy 1e-13) from the initial state to the
// predicted contact time: the centres are then R_t + R_i apart, with the requested speed and
// angle, each to 1e-6 relative (b to 1e-6 absolute), for hyperbolic, parabolic and elliptic
// orbits (v_c above, at and below v_esc), head-on to grazing. G = 1 units.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "sph/core/error.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/impact.hpp"

namespace {

using namespace sph;
using namespace sph::icgen;

int two_body(double, const double y[], double dydt[], void* params) {
  const double mu = *static_cast<double*>(params);
  const double r = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  for (int c = 0; c < 3; ++c) {
    dydt[c] = y[3 + c];
    dydt[3 + c] = -mu * y[c] / (r * r * r);
  }
  return GSL_SUCCESS;
}

/// State (r, v) after time t from (r0, v0).
std::array<double, 6> integrate(double mu, const ImpactOrbit& o, double t) {
  gsl_odeiv2_system sys{two_body, nullptr, 6, &mu};
  gsl_odeiv2_driver* d =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6 * t, 1e-15, 1e-13);
  std::array<double, 6> y{o.r0[0], o.r0[1], o.r0[2], o.v0[0], o.v0[1], o.v0[2]};
  double time = 0;
  const int status = gsl_odeiv2_driver_apply(d, &time, t, y.data());
  gsl_odeiv2_driver_free(d);
  EXPECT_EQ(status, GSL_SUCCESS);
  return y;
}

struct Case {
  double vc_over_vesc, angle_deg, separation;
};

TEST(IcgenImpact, KeplerContact) {
  const double mt = 0.7, mi = 0.3, rc = 1.0, mu = mt + mi;
  const double v_esc = std::sqrt(2 * mu / rc);
  const Case cases[] = {{1.5, 0, 3}, {1.5, 30, 3}, {1.5, 60, 5}, {1.5, 90, 3},   // hyperbolic
                        {1.0, 0, 3}, {1.0, 45, 3}, {1.0, 80, 5},                 // parabolic
                        {0.9, 0, 3}, {0.9, 30, 3}, {0.9, 45, 2}, {0.95, 89, 2},  // elliptic
                        {3.0, 45, 1}};                                           // start at contact
  for (const Case& c : cases) {
    ImpactOrbitSpec sp;
    sp.mass_target = mt;
    sp.mass_impactor = mi;
    sp.contact_distance = rc;
    sp.contact_speed = c.vc_over_vesc * v_esc;
    sp.impact_parameter = std::sin(c.angle_deg * constants::pi / 180);
    if (c.angle_deg == 90) sp.impact_parameter = 1;
    sp.initial_distance = c.separation * rc;
    sp.gravitational_constant = 1.0;
    const ImpactOrbit o = solve_impact_orbit(sp);
    EXPECT_NEAR(o.v_esc, v_esc, 1e-15);
    EXPECT_NEAR(std::hypot(o.r0[0], o.r0[1], o.r0[2]), sp.initial_distance, 1e-14);
    EXPECT_GE(o.r0[1], 0.0);
    EXPECT_LE(o.r0[0], 1e-12);  // the impactor comes from the -x side
    std::array<double, 6> y{o.r0[0], o.r0[1], o.r0[2], o.v0[0], o.v0[1], o.v0[2]};
    if (o.contact_time > 0) y = integrate(mu, o, o.contact_time);
    const double r = std::hypot(y[0], y[1], y[2]), v = std::hypot(y[3], y[4], y[5]);
    const double cross = std::abs(y[0] * y[4] - y[1] * y[3]);
    const double b = cross / (r * v), vr = (y[0] * y[3] + y[1] * y[4]) / r;
    std::printf(
        "v_c %.2f v_esc, angle %4.1f, S %.0f: t_c %.6f, e %.4f, |r/r_c-1| %.1e, "
        "|v/v_c-1| %.1e, |b-b_req| %.1e\n",
        c.vc_over_vesc, c.angle_deg, c.separation, o.contact_time, o.eccentricity,
        std::abs(r / rc - 1), std::abs(v / sp.contact_speed - 1),
        std::abs(b - sp.impact_parameter));
    EXPECT_NEAR(r / rc, 1.0, 1e-6);
    EXPECT_NEAR(v / sp.contact_speed, 1.0, 1e-6);
    EXPECT_NEAR(b, sp.impact_parameter, 1e-6);
    EXPECT_LE(vr, 1e-6 * v);  // approaching (or at periapsis for a grazing contact)
    // v_inf^2 = v_c^2 - v_esc^2 (0 for bound and parabolic orbits; the square root of the
    // parabolic case's round-off is ~1e-8).
    EXPECT_NEAR(o.v_inf * o.v_inf,
                std::max(0.0, sp.contact_speed * sp.contact_speed - v_esc * v_esc), 1e-14);
  }
}

// Before the predicted contact time the bodies are still apart (the contact found is the
// first one).
TEST(IcgenImpact, NoEarlierContact) {
  ImpactOrbitSpec sp{1.0, 1.0, 1.0, 2.5, 0.5, 4.0, 1.0};  // v_esc = 2
  const ImpactOrbit o = solve_impact_orbit(sp);
  for (double f : {0.25, 0.5, 0.9, 0.99, 0.999}) {
    const auto y = integrate(2.0, o, f * o.contact_time);
    EXPECT_GT(std::hypot(y[0], y[1], y[2]), 1.0 + 1e-9) << f;
  }
}

TEST(IcgenImpact, BadInput) {
  ImpactOrbitSpec sp{0.7, 0.3, 1.0, 0.8 * std::sqrt(2.0), 0.0, 3.0, 1.0};
  // Head-on at 0.8 v_esc: apoapsis at 1 / 0.36 = 2.78 < 3.
  EXPECT_THROW(solve_impact_orbit(sp), InputError);
  sp.initial_distance = 2.5;
  EXPECT_NO_THROW(solve_impact_orbit(sp));
  sp.impact_parameter = 1.2;
  EXPECT_THROW(solve_impact_orbit(sp), InputError);
  sp.impact_parameter = 0.5;
  sp.initial_distance = 0.5;
  EXPECT_THROW(solve_impact_orbit(sp), InputError);
  sp.initial_distance = 2;
  sp.contact_speed = 0;
  EXPECT_THROW(solve_impact_orbit(sp), InputError);
}

/// n particles with the fields a body file carries.
Particles body_particles(std::size_t n) {
  Particles p(n);
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::particle_id, Field::material_id})
    p.require(f);
  return p;
}

io::Snapshot point_body(double m, double radius, std::array<double, 3> x, std::array<double, 3> v,
                        std::int64_t id, std::int64_t mat) {
  io::Snapshot s;
  s.particles = body_particles(1);
  auto px = s.particles.vec(Field::position), pv = s.particles.vec(Field::velocity);
  for (int c = 0; c < 3; ++c) {
    px[c][0] = x[static_cast<std::size_t>(c)];
    pv[c][0] = v[static_cast<std::size_t>(c)];
  }
  s.particles.real(Field::mass)[0] = m;
  s.particles.real(Field::smoothing_length)[0] = 0.1;
  s.particles.real(Field::internal_energy)[0] = 1;
  s.particles.integer(Field::particle_id)[0] = id;
  s.particles.integer(Field::material_id)[0] = mat;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", radius);
  s.parameters = {{body_radius_key, buf}};
  return s;
}

// Two one-particle bodies through the whole set-up: COM at the origin and at rest, the
// relative state is the orbit's, IDs unique, materials kept, the orbit in /Parameters.
TEST(IcgenImpact, AssemblePointMasses) {
  const io::Snapshot t = point_body(0.7, 0.6, {5, 6, 7}, {1, 2, 3}, 4, 100);
  const io::Snapshot i = point_body(0.3, 0.4, {-1, 0, 2}, {0, 0, 0}, 1, 101);
  ImpactSetup setup;
  setup.speed = 1.2;
  setup.angle_deg = 40;
  setup.gravitational_constant = 1;
  const ImpactResult r = assemble_impact(t, i, setup);
  const Particles& p = r.snapshot.particles;
  ASSERT_EQ(p.size(), 2u);
  const auto x = p.vec(Field::position), v = p.vec(Field::velocity);
  const auto m = p.real(Field::mass);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(m[0] * x[c][0] + m[1] * x[c][1], 0.0, 1e-14);
    EXPECT_NEAR(m[0] * v[c][0] + m[1] * v[c][1], 0.0, 1e-14);
    EXPECT_NEAR(x[c][1] - x[c][0], r.orbit.r0[static_cast<std::size_t>(c)], 1e-14);
    EXPECT_NEAR(v[c][1] - v[c][0], r.orbit.v0[static_cast<std::size_t>(c)], 1e-14);
  }
  EXPECT_NEAR(r.orbit.v_c, 1.2 * std::sqrt(2.0 / 1.0), 1e-14);
  EXPECT_NEAR(std::hypot(r.orbit.r0[0], r.orbit.r0[1]), 3.0, 1e-14);
  EXPECT_EQ(p.integer(Field::particle_id)[0], 4);
  EXPECT_EQ(p.integer(Field::particle_id)[1], 5);
  EXPECT_EQ(p.integer(Field::material_id)[0], 100);
  EXPECT_EQ(p.integer(Field::material_id)[1], 101);
  bool found = false;
  for (const auto& [k, val] : r.snapshot.parameters)
    if (k == "impact:contact_time") found = std::stod(val) == r.orbit.contact_time;
  EXPECT_TRUE(found);
  setup.angle_deg.reset();
  EXPECT_THROW(assemble_impact(t, i, setup), InputError);
}

/// A ring of four particles spinning about z at omega, centred at c, flagged as spinning.
io::Snapshot spinning_ring(std::array<double, 3> c, double omega) {
  io::Snapshot s;
  s.particles = body_particles(4);
  auto x = s.particles.vec(Field::position), v = s.particles.vec(Field::velocity);
  const double px[4] = {1, 0, -1, 0}, py[4] = {0, 1, 0, -1};
  for (std::size_t i = 0; i < 4; ++i) {
    x.x[i] = c[0] + px[i];
    x.y[i] = c[1] + py[i];
    x.z[i] = c[2];
    v.x[i] = -omega * py[i];
    v.y[i] = omega * px[i];
    s.particles.real(Field::mass)[i] = 0.25;
    s.particles.real(Field::smoothing_length)[i] = 0.1;
    s.particles.real(Field::internal_energy)[i] = 1;
    s.particles.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i) + 1;
    s.particles.integer(Field::material_id)[i] = 101;
  }
  s.parameters = {
      {body_radius_key, "1.5"}, {body_spin_period_key, "10"}, {body_spin_axis_key, "0 0 1"}};
  return s;
}

// The spin survives the set-up and its axis is turned where it was asked: the body's angular
// momentum about its centre of mass keeps its size (to rounding) and points along the given
// axis, for a general axis and for the reversed one (the half-turn branch).
TEST(IcgenImpact, SpinAxisTurnedWithTheBody) {
  const io::Snapshot t = spinning_ring({3, -2, 1}, 0.5);
  const io::Snapshot i = point_body(0.3, 0.4, {-1, 0, 2}, {0, 0, 0}, 1, 101);
  for (const std::array<double, 3> axis :
       {std::array<double, 3>{1, 2, 2}, std::array<double, 3>{0, 0, -1},
        std::array<double, 3>{0, 0, 1}}) {
    ImpactSetup setup;
    setup.speed = 1.2;
    setup.angle_deg = 30;
    setup.gravitational_constant = 1;
    setup.target_spin_axis = axis;
    const ImpactResult r = assemble_impact(t, i, setup);
    const Particles& p = r.snapshot.particles;
    const auto x = p.vec(Field::position), v = p.vec(Field::velocity);
    double c[3] = {0, 0, 0}, V[3] = {0, 0, 0}, L[3] = {0, 0, 0};
    for (std::size_t k = 0; k < 4; ++k)
      for (int d = 0; d < 3; ++d) {
        c[d] += x[d][k] / 4;
        V[d] += v[d][k] / 4;
      }
    for (std::size_t k = 0; k < 4; ++k) {
      const double dx[3] = {x.x[k] - c[0], x.y[k] - c[1], x.z[k] - c[2]};
      const double dv[3] = {v.x[k] - V[0], v.y[k] - V[1], v.z[k] - V[2]};
      L[0] += 0.25 * (dx[1] * dv[2] - dx[2] * dv[1]);
      L[1] += 0.25 * (dx[2] * dv[0] - dx[0] * dv[2]);
      L[2] += 0.25 * (dx[0] * dv[1] - dx[1] * dv[0]);
    }
    const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double L0 = 0.5;  // I omega = 4 * 0.25 * 1^2 * 0.5
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(L[d], L0 * axis[static_cast<std::size_t>(d)] / n, 1e-14) << d;
  }
  // Asking to turn a body that does not spin is an error naming the option.
  ImpactSetup bad;
  bad.speed = 1.2;
  bad.angle_deg = 30;
  bad.gravitational_constant = 1;
  bad.impactor_spin_axis = std::array<double, 3>{1, 0, 0};
  try {
    (void)assemble_impact(t, i, bad);
    FAIL() << "a non-spinning impactor was turned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--impactor-spin-axis"), std::string::npos);
  }
}

}  // namespace
