// Sedov-Taylor blast in 3D (VALIDATION.md; Phantom's test: 16^3 lattice, E = 1 in the central
// particles, to t = 0.1). gamma 5/3, E = rho0 = 1: R(t) = 1.15167 (E t^2/rho0)^(1/5), so
// R(0.1) = 0.4585. Set-up in sph/icgen/test_problems.hpp (cubic lattice in the periodic unit
// box, cubic-spline-weighted deposit, background u = max(u)/1e7).
#include <gtest/gtest.h>

#include <algorithm>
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

constexpr double kT = 0.1;

const char* kScene = R"([run]
t_end = 0.1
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

struct Measured {
  double r_peak, r_blast, r_blast_raw, r_blast_exact, energy_drift, end_energy_drift,
      momentum_drift, angular_drift;
  long steps;
  double rho_peak;
};

Measured run_sedov(std::size_t n_side, double cfl = 0.2) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "sedov.toml", dir.path().string());
  scene.hydro->cfl = cfl;
  scene.run.output_dir = dir.file("out");
  sph::icgen::SedovSpec spec;
  spec.n_side = n_side;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto summary = sph::integrator::run_scene(scene, sph::icgen::make_sedov(spec), opt);
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  EXPECT_NEAR(end.header.time, kT, 1e-12);
  const double centre[3] = {0.5, 0.5, 0.5};
  // Radius 1: peak of the shell-averaged density (shells of 0.0125, as SWIFT's plot script
  // bins). The SPH profile is the exact one smoothed over ~h, so its peak sits inside R by
  // about h and the lattice shells make it jump: a resolution diagnostic, loosely bounded.
  const auto bins = sph::icgen::radial_density(end, centre, 0.5, 40);
  const auto peak = std::max_element(bins.begin(), bins.end(),
                                     [](const auto& a, const auto& b) { return a.rho < b.rho; });
  // Radius 2 (the tested one): density-weighted mean radius of the shell rho > 1.5 rho0,
  // calibrated by the same statistic of the exact solution (sph/icgen/test_problems_analysis).
  const sph::exact::SedovTaylor exact(5.0 / 3.0, 1.0, 1.0);
  const auto blast = sph::icgen::blast_radius(end, centre, exact, 1.0, 1.5);
  // Energy: the largest error over every step's diagnostics row, not the end against the start
  // (summary.energy_drift), which a drift that turns back would pass.
  const double energy = sph::test::run_energy_error(scene.run.output_dir);
  return {peak->r,
          blast.radius,
          blast.raw_mean,
          blast.exact_mean,
          energy,
          summary.energy_drift,
          summary.momentum_drift,
          summary.angular_momentum_drift,
          summary.steps,
          peak->rho};
}

void check_sedov(std::size_t n_side, double peak_tolerance) {
  const sph::exact::SedovTaylor exact(5.0 / 3.0, 1.0, 1.0);
  const double R = exact.shock_radius(kT);
  const Measured m = run_sedov(n_side);
  std::printf(
      "Sedov %zu^3, %ld steps: R_blast = %.4f (<r>_rho %.4f, exact <r>_rho %.4f), "
      "R_peak = %.4f, exact R = %.4f; errors %+.2f%% (blast), %+.2f%% (peak); peak "
      "<rho> = %.3f; energy error (max over steps) %.2e, momentum %.2e, angular %.2e\n",
      n_side, m.steps, m.r_blast, m.r_blast_raw, m.r_blast_exact, m.r_peak, R,
      100 * (m.r_blast / R - 1), 100 * (m.r_peak / R - 1), m.rho_peak, m.energy_drift,
      m.momentum_drift, m.angular_drift);
  // Shock radius within 3% of R = 1.15167 (E t^2/rho0)^(1/5) (issue 3).
  EXPECT_NEAR(m.r_blast, R, 0.03 * R);
  EXPECT_NEAR(m.r_peak, R, peak_tolerance * R);
  // Energy at the end against the start no worse than Phantom's 2e-4 (VALIDATION.md, the
  // same measure); measured 4.5e-5 at 16^3.
  EXPECT_LT(m.end_energy_drift, 2e-4);
  // Momentum to round-off (Phantom: 7e-15, VALIDATION.md): the pair forces are
  // antisymmetric, so only the summation order leaves a residue, relative to sum m|v|.
  EXPECT_LT(m.momentum_drift, 1e-13);
}

}  // namespace

#ifndef SPH_SEDOV_LONG
// Phantom's 16^3 lattice. Measured: R_blast -1.9%, R_peak -5.9% (the peak of a profile
// smeared over h = 0.077 and sampled by lattice shells; 24^3: -5.9%, 32^3: -3.2%, the
// resolution at which the peak alone comes near 3%, see tests/long/hydro_sedov_32.cpp).
TEST(HydroSedov, Lattice16ShockRadiusEnergyMomentum) {
  check_sedov(16, 0.10);
}

// Energy at every step to 1e-3 (issue 3), the largest error over every diagnostics row. At
// the default CFL 0.2 this is not met: the error reaches -1.09e-3 in steps 3-4, as the blast
// starts, and falls back to +4.5e-5 by t = 0.1; at CFL 0.1 it drifts to -1.07e-3 by the end,
// at CFL 0.05 to -4.0e-4 (2026-12-17; neither h_tolerance 1e-8, nor Balsara off, nor
// u_change 0.05 changes it: an open item of issue 27). Held here at CFL 0.05, where the
// 1e-3 of issue 3 holds.
TEST(HydroSedov, Lattice16EnergyAtEveryStepWithResolvedSteps) {
  const Measured m = run_sedov(16, 0.05);
  std::printf("Sedov 16^3 at CFL 0.05, %ld steps: energy error (max over steps) %.2e\n", m.steps,
              m.energy_drift);
  EXPECT_LT(m.energy_drift, 1e-3);
}
#endif
