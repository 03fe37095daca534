// Sod (1978) shock tube in 3D, SWIFT's set-up (VALIDATION.md): periodic box 2 x 0.5 x 0.5,
// equal-mass particles on two FCC (close-packed) lattices with spacings a and 2a, so the 8:1
// density ratio is made by particle number (sph/icgen/test_problems.hpp). Compared along x
// in bins against the exact Riemann solution (gamma 5/3, SWIFT's and Phantom's choice) at
// t = 0.2 in the window [0.5, 1.5] around the diaphragm at x = 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sph/analysis/exact/riemann.hpp"
#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.2;
constexpr double kGamma = 5.0 / 3.0;

const char* kScene = R"([run]
t_end = 0.2
dimension = 3
checkpoint_every = 0
[box]
periodic = [2.0, 0.5, 0.5]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.0
beta = 2.0
balsara = true
[artificial_conductivity]
alpha_u = 1.0
[materials.0]
gamma = 1.6666666666666667
)";

TEST(HydroSod3D, PeriodicFccLatticeMatchesExactAlongX) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "sod3d.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::icgen::SodSpec spec;
  spec.dimension = 3;
  spec.resolution = 10;  // 8 * 10^3 + 10^3 = 9000 particles; dense spacing a = 0.05
  spec.gamma = kGamma;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto summary = sph::integrator::run_scene(scene, sph::icgen::make_sod(spec), opt);
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  const auto exact = sph::exact::solve_riemann({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, kGamma);
  const sph::icgen::ShockTubeWindow w;
  const double a = 0.5 / static_cast<double>(spec.resolution);
  const double l1 = sph::icgen::shock_tube_l1_density_binned(end, exact, w, 40);
  const double p_star = sph::icgen::shock_tube_star_pressure(end, exact, w, kGamma, 2 * a);
  const double shock = sph::icgen::shock_tube_shock_position(end, exact, w, a);
  const double shock_exact = 1.0 + exact.right_head * kT;
  // The largest energy error over every step's row, not the end against the start.
  const double energy = sph::test::run_energy_error(scene.run.output_dir);
  std::printf(
      "Sod 3D, %zu particles, %ld steps: binned L1(rho) = %.5f, p* = %.5f (exact %.5f), "
      "shock x = %.5f (exact %.5f), energy error %.2e (max over steps; end %.2e)\n",
      end.particles.size(), summary.steps, l1, p_star, exact.p_star, shock, shock_exact, energy,
      summary.energy_drift);
  // Tolerances: with 10 FCC cells across the dense half's width, h is 0.039 (dense) to
  // 0.078 (sparse), so the captured profile is smeared over ~0.1-0.2 in x. L1 of density in
  // 3D converges as N^-1/3 (VALIDATION.md), four times slower than in 1D; the 1D runs here
  // give 2.2e-2 at 96 particles across the dense half (h = 0.013). Bound 0.04; measured 0.024.
  EXPECT_LT(l1, 0.04);
  // p* within 3% (twice the 1D run's deficit at similar h, the plateau being only ~4 sparse
  // spacings wide here); measured +1.2%.
  EXPECT_NEAR(p_star, exact.p_star, 0.03 * exact.p_star);
  // Shock within half a sparse-side smoothing length, h_R / 2 = eta (2a) / 4^(1/3) / 2 =
  // 0.039 (mid-level crossing of a shock spread over a few h); measured -0.015.
  EXPECT_NEAR(shock, shock_exact, 0.5 * 1.2348 * 2 * a / std::cbrt(4.0));
  // Energy with the global step: 1e-3 (issue 3).
  EXPECT_LT(energy, 1e-3);
}

}  // namespace
