// Stability case 1 (issue 8): a strong Sedov blast, energy contrast 1e7 >= 1e6 over the cold
// background (sph/icgen/test_problems.hpp: E = 1 deposited with a cubic-spline weight in the
// central particles of a cubic lattice in the periodic unit box, rho0 = 1, gamma 5/3).
// Small lattice (12^3 = 1728 particles) to t = 0.05, when the exact shock is at
// R = 1.15167 (E t^2 / rho0)^(1/5) = 0.348, well inside the box.
// The hard part is the contrast: the central particles' sound speed is ~sqrt(1e7) times the
// background's, so the pressure jump is 1e7 across ~h and the step must follow the hot gas.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "sph/analysis/exact/sedov.hpp"
#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.05;

const char* kScene = R"([run]
t_end = 0.05
snapshot_every = 0.0125
dimension = 3
checkpoint_every = 0
[box]
periodic = [1.0, 1.0, 1.0]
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

TEST(StabilitySedov, Contrast1e7StaysFiniteAndBounded) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "sedov.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::icgen::SedovSpec spec;
  spec.n_side = 12;
  spec.energy_contrast = 1e7;
  sph::io::Snapshot ic = sph::icgen::make_sedov(spec);
  const std::size_t n = ic.particles.size();
  const double m = 1.0 / static_cast<double>(n);
  double u_max0 = 0, u_bg = 1e300;
  for (double u : ic.particles.real(sph::Field::internal_energy)) {
    u_max0 = std::max(u_max0, u);
    u_bg = std::min(u_bg, u);
  }
  ASSERT_GE(u_max0 / u_bg, 1e6 * (1 - 1e-9));

  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = sph::integrator::run_scene(scene, std::move(ic), opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Bounds:
  //  - density in (0, 4.8 rho0]: the strong-shock limit (gamma+1)/(gamma-1) = 4 plus 20% for
  //    the SPH overshoot at a shock of h ~ 0.1 (measured peak well below); the evacuated
  //    centre only has to stay positive;
  //  - u in [0.5 u_bg, E / m]: the cold background is only shocked or adiabatically
  //    compressed, so a drop far below u_bg is numerical cooling; no particle can hold more
  //    than the whole blast energy;
  //  - dt >= 1e-7: the first steps are set by the hot centre (c ~ 15, H ~ 0.2, dt ~ 1e-3);
  //    a collapse (the failure mode of a 1e7 pressure jump) is orders of magnitude below;
  //  - energy within 2e-3: the validation run (tests/validation/hydro_sedov.cpp, 16^3) holds
  //    1e-3 at t = 0.1; here the lattice is coarser and the time shorter, 2x margin.
  sph::test::StabilityBounds b;
  b.rho = {1e-12, 4.8};
  b.u = {0.5 * u_bg, 1.0 / m};
  b.dt_floor = 1e-7;
  b.energy_bound = 2e-3;
  b.snapshot_every = 0.0125;
  b.t_end = kT;
  const auto rec = sph::test::check_run(scene.run.output_dir, b);

  // Physical check: the blast radius (density-weighted shell radius calibrated by the exact
  // solution, sph/icgen/test_problems_analysis.hpp) within 10% of R(t): at 12^3 the shock is
  // smeared over h ~ 0.1 = 30% of R, so the validation suite's 3% is not expected here.
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  const sph::exact::SedovTaylor exact(5.0 / 3.0, 1.0, 1.0);
  const double centre[3] = {0.5, 0.5, 0.5};
  const auto blast = sph::icgen::blast_radius(end, centre, exact, 1.0, 1.5);
  const double R = exact.shock_radius(kT);
  std::printf("strong Sedov 12^3 (contrast %.1e): %ld steps, %.1f s wall; rho %.3g..%.3f, "
              "u %.3g..%.3g (E/m %.3g), dt_min %.3g, energy error %.2e (summary %.2e); "
              "R_blast %.4f vs exact %.4f (%+.1f%%)\n",
              u_max0 / u_bg, summary.steps, wall, rec.rho.lo, rec.rho.hi, rec.u.lo, rec.u.hi,
              1.0 / m, rec.dt_min, rec.energy_error, summary.energy_drift, blast.radius, R,
              100 * (blast.radius / R - 1));
  EXPECT_NEAR(blast.radius, R, 0.10 * R);
}

}  // namespace
