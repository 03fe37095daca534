// Stability case 3 (issue 8): a 20 km/s impact of a small basalt projectile into a basalt
// target (Tillotson, material 103, Benz & Asphaug 1999), no gravity (metre scale: the
// escape speed is ~1 cm/s). Target: FCC sphere of radius 8 m, projectile: FCC sphere of
// radius 3 m (a = 2 m, ~1180 particles of 5400 kg, cold: rho0 = 2700 kg/m^3, u = 0, P = 0),
// the projectile one spacing from the target's surface, moving at 20 km/s along +x, hitting
// 2 m off-centre (b ~ 0.18) so that the flow is not mirror symmetric. Run to 1e-3 s, when the
// projectile's undisturbed path would be 20 m (it is stopped and vaporised in the target).
// At 20 km/s the shocked gas reaches u ~ (v/2)^2 / 2 = 5e7 J/kg > E_cv = 1.82e7 J/kg: the
// vaporised Tillotson branch; the ejecta expand into the cold-expanded and hybrid branches.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sph/icgen/lattice.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 1e-3;
constexpr double kV = 2.0e4;
constexpr double kRho0 = 2700, kA = 2.0, kRt = 8.0, kRp = 3.0;

const char* kScene = R"([run]
t_end = 1e-3
snapshot_every = 2.5e-4
dimension = 3
checkpoint_every = 0
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.5
beta = 3.0
balsara = true
)";

std::vector<std::array<double, 3>> ball(double radius, std::array<double, 3> c) {
  const auto cells = static_cast<std::size_t>(std::ceil(2 * radius / kA)) + 1;
  const double lo = -0.5 * static_cast<double>(cells) * kA;
  std::vector<std::array<double, 3>> pts;
  for (const auto& q : sph::icgen::fcc_lattice({{lo, lo, lo}, {cells, cells, cells}, kA}))
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] <= radius * radius)
      pts.push_back({q[0] + c[0], q[1] + c[1], q[2] + c[2]});
  return pts;
}

TEST(StabilityBasaltImpact, TwentyKmPerSecondStaysFiniteAndEjects) {
  auto pts = ball(kRt, {0, 0, 0});
  const std::size_t n_target = pts.size();
  const auto proj = ball(kRp, {-(kRt + kRp + kA), 2.0, 0});
  pts.insert(pts.end(), proj.begin(), proj.end());
  const double m = kRho0 * kA * kA * kA / 4;  // FCC: 4 per cubic cell
  sph::io::Snapshot ic = sph::test::make_points(pts, m, 1.2348 * kA / std::cbrt(4.0), 0.0, 103);
  auto v = ic.particles.vec(sph::Field::velocity);
  for (std::size_t i = n_target; i < pts.size(); ++i) v.x[i] = kV;
  const std::size_t n = pts.size();
  const double M = m * static_cast<double>(n);

  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "impact.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = sph::integrator::run_scene(scene, std::move(ic), opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Bounds:
  //  - density in [1e-3 rho0, 4 rho0]: Tillotson basalt shocked by a 10 km/s particle
  //    speed compresses to ~2 rho0; 4 rho0 is beyond any Hugoniot state of a solid
  //    (a runaway); vapour and ejecta expand, but in 5e-4 s an ejected particle keeps
  //    neighbours within its growing h, so 1e-3 rho0 is the floor of a sane kernel sum;
  //  - u in [0, v^2/2 = 2e8 J/kg]: u >= 0 is the cold start; no particle can be heated
  //    beyond the projectile's whole specific kinetic energy (the shocked states hold
  //    ~ (v/2)^2 / 2 = 5e7 J/kg);
  //  - dt >= 1e-9 s: the CFL step at v_sig ~ 3 v = 60 km/s and H ~ 2.3 m is ~ 1.5e-5 s;
  //  - energy within 2e-2: a shock-dominated run at ~100 particles across the contact,
  //    with the global step; the viscosity conserves energy exactly in the continuum and
  //    the residue is the leapfrog's error over a step that resolves the contact by few
  //    steps (printed below; measured 1.9e-3). No source gives a bound for this case: 2e-2 is
  //    a runaway detector (a bad step or a particle on a wrong EOS branch breaks energy at
  //    order 1), kept 10x above the measured value; energy conservation with shocks is tested
  //    against a source in tests/validation/hydro_sedov.cpp (Phantom's 2e-4, asserted 1e-3).
  sph::test::StabilityBounds b;
  b.rho = {1e-3 * kRho0, 4 * kRho0};
  b.u = {0.0, 0.5 * kV * kV};
  b.dt_floor = 1e-9;
  b.energy_bound = 2e-2;
  b.snapshot_every = 2.5e-4;
  b.t_end = kT;
  const auto rec = sph::test::check_run(scene.run.output_dir, b);

  // Ejecta: mass outside the target's original radius (+ one spacing) moving away from its
  // centre faster than 3 km/s (basalt's bulk sound speed sqrt(A / rho0) = 3.1 km/s: nothing
  // elastic moves that fast; it is shock-driven ejecta/vapour).
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  const auto& p = end.particles;
  const auto x = p.vec(sph::Field::position), ve = p.vec(sph::Field::velocity);
  const auto mass = p.real(sph::Field::mass);
  double ejecta = 0, v_out_max = 0, u_vap = 0;
  const auto uu = p.real(sph::Field::internal_energy);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    const double vr = (x.x[i] * ve.x[i] + x.y[i] * ve.y[i] + x.z[i] * ve.z[i]) / r;
    if (r > kRt + kA && vr > 3.0e3) ejecta += mass[i];
    if (r > kRt + kA) v_out_max = std::max(v_out_max, vr);
    if (uu[i] > 1.82e7) u_vap += mass[i];
  }
  std::printf(
      "basalt impact %zu particles (%zu target): %ld steps, %.1f s wall; rho/rho0 "
      "%.3g..%.3f, u %.3g..%.3g J/kg, dt_min %.3g s, energy error %.2e (summary "
      "%.2e); ejecta (r > R_t + a, v_r > 3 km/s) %.3f of the mass, fastest %.1f km/s; "
      "vaporised (u > E_cv) %.3f\n",
      n, n_target, summary.steps, wall, rec.rho.lo / kRho0, rec.rho.hi / kRho0, rec.u.lo, rec.u.hi,
      rec.dt_min, rec.energy_error, summary.energy_drift, ejecta / M, v_out_max / 1e3, u_vap / M);
  // At least 1% of the mass (12 particles) leaves as fast ejecta: the projectile alone is 9%
  // of the mass, and most of it and the shocked target rim are thrown out at > c.
  EXPECT_GT(ejecta / M, 0.01);
}

}  // namespace
