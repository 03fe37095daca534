// [damping] (integrator/simulation.cpp): dv/dt = -v / tau, the settling drag of icgen's relax.
// A body moving uniformly with nothing else acting (no hydro, no gravity: a rigid cube of 27
// particles) slows exactly as v(t) = v0 exp(-t/tau) and travels x(t) - x0 = v0 tau (1 -
// exp(-t/tau)); its kinetic energy is E_kin(0) exp(-2t/tau).
//
// Tolerance from the integrator's own error. Kick-drift-kick evaluates a = -v/tau once per
// step, at the predicted end-of-step velocity, and reuses it for the next step's first half
// kick: per step (x = dt/tau, A = a dt) v' = v (1 - x/2) + A (1 - x)/2, A' = -x (v + A). The
// growing root of that map is 1 - x + x^2/2 + x^3/4 + O(x^4), whose log is -x + 5x^3/12, so
// v(t) = v0 exp(-t/tau) (1 + (5/12)(t/tau) x^2): 1.25e-4 at t = 3 tau with dt = tau/100 (the
// run reproduces it to three digits). The path, x - x0 = sum v_half dt, carries the same
// relative error at most, plus the drift's own x^2/6 per unit of the path. Bounds: twice
// these estimates (2.5e-4 for v, 4.7e-4 for the path, 5.0e-4 for E_kin, which doubles the
// velocity's relative error). A damping rate wrong by 1% changes v(3 tau) by 3%; a wrong sign
// makes v grow 400-fold.
#include "sph/physics/damping/damping.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

TEST(Damping, UniformMotionDecaysExponentially) {
  constexpr double tau = 2.0, t_end = 3 * tau, dt = tau / 100;
  const double v0[3] = {3.0, -1.0, 0.5};
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) pts.push_back({0.1 * i, 0.1 * j, 0.1 * k});
  io::Snapshot ic = test::make_points(pts, 1.0 / 27, 0.1, 1.0, 0);
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < pts.size(); ++i) ic.particles.vec(Field::velocity)[c][i] = v0[c];

  test::TempDir dir;
  const std::string text =
      "[run]\nt_end = 6.0\ndt_max = 0.02\ncheckpoint_every = 0\n"
      "[damping]\ntimescale = 2.0\n";
  scene::Scene scene = scene::parse_scene(text, "damping.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  integrator::RunOptions opt;
  opt.progress = false;
  const auto summary = integrator::run_scene(scene, ic, opt);
  // dt = tau / 100 throughout (nothing else limits the step; the last may be cut to land on
  // t_end, rounding can add one sliver).
  EXPECT_NEAR(static_cast<double>(summary.steps), 300.0, 1.0);

  const io::Snapshot end = icgen::last_snapshot(scene.run.output_dir);
  ASSERT_NEAR(end.header.time, t_end, 1e-12);
  const double decay = std::exp(-t_end / tau), x = dt / tau;
  const double v_tol = 2 * (5.0 / 12) * (t_end / tau) * x * x;                   // 2.5e-4
  const double path_tol = 2 * (5.0 / 12 + 1.0 / 6) * (t_end / tau + 1) * x * x;  // 4.7e-4
  double worst_v = 0, worst_x = 0;
  const auto v = end.particles.vec(Field::velocity), pos = end.particles.vec(Field::position);
  const auto ids = end.particles.integer(Field::particle_id);
  for (std::size_t i = 0; i < end.particles.size(); ++i) {
    const auto& start = pts[static_cast<std::size_t>(ids[i] - 1)];
    for (int c = 0; c < 3; ++c) {
      worst_v = std::max(worst_v, std::abs(v[c][i] / (v0[c] * decay) - 1));
      const double path = v0[c] * tau * (1 - decay);
      worst_x = std::max(worst_x, std::abs((pos[c][i] - start[c]) / path - 1));
    }
  }
  // Kinetic energy at every step's diagnostics row against E_kin(0) exp(-2 t / tau).
  const auto rows = test::read_diagnostics(scene.run.output_dir + "/diagnostics.tsv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(summary.steps) + 1);
  double worst_e = 0;
  for (const auto& r : rows)
    worst_e = std::max(worst_e,
                       std::abs(r.E_kin / (rows.front().E_kin * std::exp(-2 * r.time / tau)) - 1));
  std::printf(
      "damping tau = %.1f, dt = tau/100, to 3 tau: v/v_exact - 1 up to %.2e (bound %.1e), "
      "path %.2e (bound %.1e), E_kin over every row %.2e (bound %.1e)\n",
      tau, worst_v, v_tol, worst_x, path_tol, worst_e, 2 * v_tol);
  EXPECT_LT(worst_v, v_tol);
  EXPECT_LT(worst_x, path_tol);
  EXPECT_LT(worst_e, 2 * v_tol);
}

}  // namespace

namespace {

TEST(Damping, RotatingTargetMovesWithTheCentreOfMass) {
  // [damping] angular_velocity: the drag acts on the velocity relative to the solid-body
  // rotation about the centre of mass, carried with it. A body displaced from the origin and
  // drifting, in exactly that motion, feels no drag; one rotating about the origin instead
  // (v = Omega z x r) feels the drag of its centre of mass's missing motion, and the drag sums
  // to -M (V - V_target) = 0 on the body: linear momentum is kept.
  const double omega = 0.3, tau = 2.0;
  const double c[3] = {5.0, -2.0, 1.0}, V[3] = {0.4, 0.1, -0.2};
  sph::Particles p(27);
  for (sph::Field f :
       {sph::Field::position, sph::Field::velocity, sph::Field::acceleration, sph::Field::mass})
    p.require(f);
  auto x = p.vec(sph::Field::position), v = p.vec(sph::Field::velocity);
  auto m = p.real(sph::Field::mass);
  std::size_t i = 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int d = -1; d <= 1; ++d, ++i) {
        x.x[i] = c[0] + a;
        x.y[i] = c[1] + b;
        x.z[i] = c[2] + d;
        v.x[i] = V[0] - omega * b;
        v.y[i] = V[1] + omega * a;
        v.z[i] = V[2];
        m[i] = 1.0;
      }
  sph::scene::DampingConfig cfg;
  cfg.timescale = tau;
  cfg.angular_velocity = omega;
  sph::physics::apply_damping(p, cfg);
  const auto acc = std::as_const(p).vec(sph::Field::acceleration);
  for (std::size_t j = 0; j < p.size(); ++j)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(acc[k][j], 0.0, 1e-15) << j;
  // With deviations w_i of zero mean on top, the drag is exactly -w_i / tau, and it sums to
  // zero (momentum kept).
  auto acc_w = p.vec(sph::Field::acceleration);
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double w = (j % 2 ? 1.0 : -1.0) * (j == 26 ? 0.0 : 0.05);  // 13 up, 13 down, 1 none
    v.z[j] += w;
    for (int k = 0; k < 3; ++k) acc_w[k][j] = 0.0;
  }
  sph::physics::apply_damping(p, cfg);
  double sum = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double w = (j % 2 ? 1.0 : -1.0) * (j == 26 ? 0.0 : 0.05);
    EXPECT_NEAR(acc_w.z[j], -w / tau, 1e-15) << j;
    EXPECT_NEAR(acc_w.x[j], 0.0, 1e-15) << j;
    sum += acc_w.z[j];
  }
  EXPECT_NEAR(sum, 0.0, 1e-14);
}

}  // namespace
