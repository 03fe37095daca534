// Sod (1978) shock tube in 1D against the exact Riemann solution (sph/analysis/exact/riemann),
// gamma 1.4 and 5/3 (VALIDATION.md): L1 density error at three resolutions and its convergence
// order, the star-region pressure p* and the shock position at t = 0.2.
//
// Set-up (sph/icgen/test_problems.hpp): periodic [0,2), dense state on [0,1), sparse on [1,2),
// equal masses, the density ratio by spacing; cubic spline, eta 1.2348, Monaghan viscosity
// alpha 1, beta 2, no Balsara switch (a 1D tube has no shear), Price (2008) conductivity
// alpha_u 1 to smooth the contact. The comparison window [0.5, 1.5] holds the tube at x = 1
// and is clear of the mirrored tube at x = 0 = 2 up to t = 0.2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sph/analysis/exact/riemann.hpp"
#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.2;

std::string scene_text(double gamma) {
  char g[64];
  std::snprintf(g, sizeof g, "%.17g", gamma);
  return std::string(R"([run]
t_end = 0.2
dimension = 1
checkpoint_every = 0
[box]
periodic = [2.0, 0.0, 0.0]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.0
beta = 2.0
balsara = false
[artificial_conductivity]
alpha_u = 1.0
[materials.0]
gamma = )") + g + "\n";
}

struct SodResult {
  double l1, p_star, shock_x;
};

SodResult run_sod(double gamma, std::size_t dense) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(scene_text(gamma), "sod1d.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::icgen::SodSpec spec;
  spec.dimension = 1;
  spec.resolution = dense;
  spec.gamma = gamma;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  sph::integrator::run_scene(scene, sph::icgen::make_sod(spec), opt);
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  EXPECT_NEAR(end.header.time, kT, 1e-12);
  const auto exact = sph::exact::solve_riemann({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, gamma);
  const sph::icgen::ShockTubeWindow w;
  const double dx = 1.0 / static_cast<double>(dense);
  SodResult r;
  r.l1 = sph::icgen::shock_tube_l1_density(end, exact, w);
  // Star pressure: keep 5 dense spacings' worth of smoothing (about 2 H) off each wave.
  r.p_star = sph::icgen::shock_tube_star_pressure(end, exact, w, gamma, 10 * dx);
  // Bins of two sparse-side spacings (16 dx) on the pre-shock side.
  r.shock_x = sph::icgen::shock_tube_shock_position(end, exact, w, 8 * dx);
  return r;
}

void check_sod(double gamma) {
  const auto exact = sph::exact::solve_riemann({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, gamma);
  const std::vector<std::size_t> dense{96, 192, 384};
  std::vector<SodResult> res;
  for (std::size_t n : dense) {
    res.push_back(run_sod(gamma, n));
    std::printf("Sod 1D gamma %.4f, %zu dense: L1(rho) = %.5f, p* = %.5f (exact %.5f), "
                "shock x = %.5f (exact %.5f)\n",
                gamma, n, res.back().l1, res.back().p_star, exact.p_star, res.back().shock_x,
                1.0 + exact.right_head * kT);
  }
  // Convergence order: least-squares slope of log L1 against log N. SPH converges at about
  // first order in h on this problem (VALIDATION.md; Price 2012, sec. 5.2); the issue asks
  // for >= 0.7.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < dense.size(); ++k) {
    const double lx = std::log(static_cast<double>(dense[k])), ly = std::log(res[k].l1);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double nk = static_cast<double>(dense.size());
  const double order = -(nk * sxy - sx * sy) / (nk * sxx - sx * sx);
  std::printf("Sod 1D gamma %.4f: L1 convergence order %.3f\n", gamma, order);
  EXPECT_GE(order, 0.7);
  for (std::size_t k = 1; k < dense.size(); ++k) EXPECT_LT(res[k].l1, res[k - 1].l1);
  const SodResult& fine = res.back();
  // Star pressure within 2% of the exact p*: the plateau's post-shock ringing with alpha 1
  // is of order 1% (Price 2008, fig. 3 shows the same level); measured 0.7% (gamma 1.4) and
  // 0.6% (5/3) at 384 dense particles.
  EXPECT_NEAR(fine.p_star, exact.p_star, 0.02 * exact.p_star);
  // Shock position within 2 sparse-side smoothing lengths (2 h_R = 2 * 1.2348 * 8/384 =
  // 0.051): a captured shock is spread over a few h (Monaghan 1997), so its mid-level
  // crossing sits within that of the exact one (measured: within 0.002).
  const double h_right = 1.2348 * 8.0 / static_cast<double>(dense.back());
  EXPECT_NEAR(fine.shock_x, 1.0 + exact.right_head * kT, 2 * h_right);
  // L1 at the finest resolution below 0.012: the measured 2.2e-2 at 96 dense particles,
  // reduced at the required order 0.7 over a factor 4 in N, gives 0.0083; measured 7.4e-3
  // (gamma 1.4) and 7.3e-3 (5/3). The bound leaves ~50% for platform noise.
  EXPECT_LT(fine.l1, 0.012);
}

TEST(HydroSod1D, Gamma14ConvergesToExactSolution) { check_sod(1.4); }
TEST(HydroSod1D, Gamma53ConvergesToExactSolution) { check_sod(5.0 / 3.0); }

}  // namespace
