// Stability case 2 (issue 8): the Noh (1987) implosion, infinite Mach number (P0 = 1e-6 on
// rho0 = 1, v = -r_hat: Mach ~ 1e3 and unbounded in the limit), short run. Set-up
// sph/icgen/test_problems.hpp: FCC sphere of radius 1, 12 cells across (~3600 particles),
// open boundary, gamma 5/3, to t = 0.6 (exact shock at t/3 = 0.2, post-shock density 64).
// The hard part: all gas converges on one point, where the wall-heating spike and the
// vanishing h of the first arrivals can drive the step down or the density through the roof.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.6;

const char* kScene = R"([run]
t_end = 0.6
snapshot_every = 0.2
dimension = 3
checkpoint_every = 0
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.0
beta = 2.0
balsara = true
[materials.0]
gamma = 1.6666666666666667
)";

TEST(StabilityNoh, InfiniteMachImplosionStaysFiniteAndBounded) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "noh.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::icgen::NohSpec spec;
  spec.n_side = 12;
  sph::io::Snapshot ic = sph::icgen::make_noh(spec);
  const std::size_t n = ic.particles.size();
  const double u0 = ic.particles.real(sph::Field::internal_energy)[0];

  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = sph::integrator::run_scene(scene, std::move(ic), opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Bounds:
  //  - density in [0.05, 100]: the exact solution spans rho0 (1 + t/r)^2 >= 1 ahead of the
  //    shock and 64 behind it; SPH's wall heating lowers the centre, and the free outer
  //    edge has about half the bulk density (measured minimum 0.49); 100 is
  //    the 64 plus 50% a runaway spike would pass;
  //  - u in [0.5 u0, 4]: the gas is only compressed or shocked (never cooled below u0); the
  //    exact post-shock u is v^2/2 = 0.5, but SPH's wall heating (Noh 1987) puts several
  //    times that into the first particles to reach the centre, which are then compressed
  //    by the pressure of all the gas behind them (pdV work, not their own kinetic energy);
  //    measured 3.05 here (12 cells, t = 0.6); 4 = 8 v^2/2 bounds a runaway;
  //  - dt >= 1e-6: the CFL step at the centre, H ~ 0.05 / v_sig ~ 3, is ~ 3e-3;
  //  - energy within 1e-2: the validation run holds ~1e-3 to t = 0.6; the converging flow
  //    turns kinetic into internal energy by viscosity, which the global step conserves to
  //    the integration error.
  sph::test::StabilityBounds b;
  b.rho = {0.05, 100};
  b.u = {0.5 * u0, 4.0};
  b.dt_floor = 1e-6;
  b.energy_bound = 1e-2;
  b.snapshot_every = 0.2;
  b.t_end = kT;
  const auto rec = sph::test::check_run(scene.run.output_dir, b);

  // Physical check: a shocked core has formed. The peak shell-averaged density inside r < 0.4
  // exceeds 16, the exact pre-shock density at the shock front, rho0 (1 + t/r)^2 at r = t/3
  // (VALIDATION.md, Noh 1987): the infalling gas reaches 16 by convergence alone, so only
  // shock compression takes a shell beyond it (measured 19.2; the validation run at 16 cells
  // to the same t = 0.6 gives 27 and 20 cells 33; at 12 cells the shocked region r < 0.2 is
  // ~2.5 h wide, so the post-shock 64 is far from reached). No shell above 64 + 10%: 64 is the
  // exact solution's maximum (wall heating only lowers it at the centre); the 10% is a cap on
  // the post-shock ringing of artificial-viscosity SPH, not from a source, and far from the
  // measured value.
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  const double centre[3] = {0, 0, 0};
  const auto bins = sph::icgen::radial_density(end, centre, 0.4, 20);
  double peak = 0;
  for (const auto& bin : bins) peak = std::max(peak, bin.rho);
  std::printf(
      "Noh %zu particles: %ld steps, %.1f s wall; rho %.3g..%.3g, u %.3g..%.3g, "
      "dt_min %.3g, energy error %.2e (summary %.2e); peak shell rho %.2f\n",
      n, summary.steps, wall, rec.rho.lo, rec.rho.hi, rec.u.lo, rec.u.hi, rec.dt_min,
      rec.energy_error, summary.energy_drift, peak);
  EXPECT_GT(peak, 16.0);
  EXPECT_LT(peak, 1.1 * 64);
}

}  // namespace
