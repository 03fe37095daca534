// Noh (1987) implosion in 3D (VALIDATION.md): rho0 = 1, P0 = 1e-6, v = -r_hat, gamma 5/3.
// Exact: a shock at r = t/3 with post-shock density 64 behind it ((gamma+1)/(gamma-1))^3 and
// pre-shock density rho0 (1 + t/r)^2. SPH shows wall heating (a density dip) at the centre,
// so the post-shock density is measured as the peak of the shell-averaged profile.
// Set-up: FCC sphere of radius 1, open boundary (sph/icgen/test_problems.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.6;  // shock at r = 0.2

const char* kScene = R"([run]
t_end = 0.6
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

struct NohMeasured {
  double rho_peak, r_peak, rho_shell, pre_shock_error, energy_drift;
  long steps;
  std::size_t particles;
};

NohMeasured run_noh(std::size_t n_side) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "noh.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::icgen::NohSpec spec;
  spec.n_side = n_side;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto summary = sph::integrator::run_scene(scene, sph::icgen::make_noh(spec), opt);
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  EXPECT_NEAR(end.header.time, kT, 1e-12);
  const auto& p = end.particles;
  const auto x = p.vec(sph::Field::position);
  const auto rho = p.real(sph::Field::density);
  const auto u = p.real(sph::Field::internal_energy);
  // No NaN anywhere (the run itself stops loudly on one; this checks the written state).
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(std::isfinite(rho[i]) && std::isfinite(u[i]) && std::isfinite(x.x[i]) &&
                std::isfinite(x.y[i]) && std::isfinite(x.z[i]))
        << "particle " << i;
  }
  const double centre[3] = {0, 0, 0};
  const auto bins = sph::icgen::radial_density(end, centre, 0.4, 20);
  NohMeasured m{0, 0, 0, 0, summary.energy_drift, summary.steps, p.size()};
  double pre_sum = 0;
  int pre_n = 0;
  for (const auto& b : bins) {
    std::printf("  r %.3f  <rho> %7.3f  (%zu)\n", b.r, b.rho, b.count);
    if (b.rho > m.rho_peak) {
      m.rho_peak = b.rho;
      m.r_peak = b.r;
    }
    // Pre-shock gas, ballistic: rho0 (1 + t/r)^2, in 0.34 < r < 0.38 (ahead of the smeared
    // shock, and inside r = 1 - t = 0.4 where gas from the sphere's edge arrives; the
    // edge's density deficit, over ~h0, reaches into this window at low resolution).
    if (b.r > 0.34 && b.r < 0.38) {
      pre_sum += std::abs(b.rho / std::pow(1 + kT / b.r, 2) - 1);
      ++pre_n;
    }
  }
  m.pre_shock_error = pre_n > 0 ? pre_sum / pre_n : 1;
  // The post-shock shell 0.1 < r < 0.2 (behind the shock at t/3 = 0.2).
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    if (r > 0.1 && r < 0.2) {
      sum += rho[i];
      ++n;
    }
  }
  m.rho_shell = n > 0 ? sum / static_cast<double>(n) : 0;
  std::printf("Noh 3D, %zu cells across, %zu particles, %ld steps: peak shell <rho> = %.2f at "
              "r = %.3f (exact 64 behind r = 0.2: error %.0f%%), <rho> in 0.1 < r < 0.2 = %.2f, "
              "pre-shock error %.1f%%, energy drift %.2e\n",
              n_side, m.particles, m.steps, m.rho_peak, m.r_peak, 100 * (m.rho_peak / 64 - 1),
              m.rho_shell, 100 * m.pre_shock_error, m.energy_drift);
  return m;
}

}  // namespace

#ifndef SPH_NOH_LONG
// 16 FCC cells across the sphere (8.6k particles, post-shock h ~ 0.02 against a shocked
// region of radius 0.2). Tolerances from the measured run, not from a published value at
// this resolution: the shocked gas is dominated by wall heating (density rising from ~9 at
// the centre to a peak of 26.9 at r = 0.27, -58% from 64; the excess entropy puts the
// smeared shock at ~0.29 instead of 0.2), the well-known SPH failure on this problem (Noh
// 1987; Price 2008 on wall heating). 20 cells across gave a peak of 33.0 (-48%): the
// approach to 64 with resolution is tests/long/hydro_noh_convergence.cpp. Held here: the
// peak above 35% of 64, nothing above 64 + 10%, the ballistic pre-shock density within 25%.
TEST(HydroNoh, PostShockDensityApproaches64) {
  const NohMeasured m = run_noh(16);
  EXPECT_GT(m.rho_peak, 0.35 * 64);
  EXPECT_LT(m.rho_peak, 1.1 * 64);
  EXPECT_LT(m.pre_shock_error, 0.25);
}
#endif
