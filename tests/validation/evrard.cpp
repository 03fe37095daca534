// Evrard (1988, MNRAS 235, 911) adiabatic collapse with hydro and self-gravity (issue 4;
// VALIDATION.md "Evrard collapse"): M = R = G = 1, rho = M / (2 pi R^2 r), u = 0.05, gamma 5/3,
// at rest, to t = 0.8 (SWIFT's end time; the bounce and the outgoing shock happen near
// t ~ 0.8-1.2). Set-up in sph/icgen/evrard.hpp (FCC lattice stretched r -> r^(3/2)).
//
// Checks:
//  - E_pot(0) against -2/3 G M^2 / R. The particle set-up is discrete and kernel-softened (the
//    density is smoothed over H near the centre, where rho ~ 1/r peaks, and the outer edge is
//    ragged), so the measured value is above -2/3: the bound is 2.5% at ~3000 particles
//    (measured 1.3%; Phantom's discreteness bound for 1000 particles in a uniform sphere is
//    3.6e-2, VALIDATION.md "Gravity"); E_tot(0) = -0.6167 to the same absolute error.
//  - Total energy conserved within 1% of |E_tot(0)| over the whole run (issue 4), with a
//    global KDK leapfrog step, tree gravity at theta 0.5 and kernel softening, and to the
//    fixed-softening level, 1e-3: measured 5.7e-4 with the softening's grad-h terms (Price &
//    Monaghan 2007, eqs. 26-27; gravity.hpp). The softening length follows h, which shrinks ~3x
//    in the core during the collapse; without the terms the potential energy changes with h
//    while no force does that work, and the drift was 0.89% (0.94% with half the step, cfl
//    0.1: not the integrator's error; 0.79% with the average pair potential alone). The same
//    run with a fixed softening 0.02 conserves energy to 4.8e-4 (second test, bound 2e-3).
//  - No NaN: every snapshot value finite (the run itself stops loudly on a bad value).
//  - The collapse is under way: E_kin(0.8) > 0.1 G M^2 / R (measured 0.28; the gas starts at
//    rest and falls for about one free-fall time, ~1.1 at the mean density).
#include "sph/icgen/evrard.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/diagnostics_columns.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

using test::read_diagnostics;

const char* kScene = R"([run]
t_end = 0.8
checkpoint_every = 0
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.0
beta = 2.0
balsara = true
[self_gravity]
mode = "tree"
opening_angle = 0.5
softening = "kernel"
gravitational_constant = 1.0
write_potential = true
[materials.0]
gamma = 1.6666666666666667
)";

struct EvrardRun {
  std::map<std::string, std::vector<double>> d;
  integrator::RunSummary summary;
  double wall = 0;
  std::size_t n = 0;
  io::Snapshot end;
};

EvrardRun run_evrard(const std::string& softening) {
  test::TempDir dir;
  std::string text = kScene;
  text.replace(text.find("softening = \"kernel\""), std::string("softening = \"kernel\"").size(),
               "softening = " + softening);
  scene::Scene scene = scene::parse_scene(text, "evrard.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  const icgen::EvrardSpec spec = icgen::evrard_spec_for_particles(3000);
  io::Snapshot ic = icgen::make_evrard(spec);
  EvrardRun r;
  r.n = ic.particles.size();
  integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  r.summary = integrator::run_scene(scene, std::move(ic), opt);
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.d = read_diagnostics(scene.run.output_dir + "/diagnostics.tsv");
  r.end = icgen::last_snapshot(scene.run.output_dir);
  return r;
}

double max_energy_error(const std::vector<double>& e_tot) {
  double m = 0;
  for (double e : e_tot) m = std::max(m, std::abs(e - e_tot.front()) / std::abs(e_tot.front()));
  return m;
}

TEST(Evrard, CollapseConservesEnergyToOnePercent) {
  EvrardRun run = run_evrard("\"kernel\"");
  auto& d = run.d;
  const auto& summary = run.summary;
  const std::size_t n = run.n;
  const double wall = run.wall;
  ASSERT_GE(d["E_tot"].size(), 2u);
  const double epot0 = d["E_pot"].front(), etot0 = d["E_tot"].front();
  const double max_rel = max_energy_error(d["E_tot"]);
  const double ekin_end = d["E_kin"].back();
  std::printf(
      "Evrard: %zu particles, %ld steps in %.1f s wall; E_pot(0) = %.5f (exact -2/3), "
      "E_tot(0) = %.5f (exact -0.6167); max |dE_tot|/|E_tot(0)| = %.3e; "
      "E_kin(0.8) = %.4f, E_pot(0.8) = %.4f; momentum drift %.2e\n",
      n, summary.steps, wall, epot0, etot0, max_rel, ekin_end, d["E_pot"].back(),
      summary.momentum_drift);
  EXPECT_NEAR(summary.time, 0.8, 1e-12);
  EXPECT_NEAR(epot0, -2.0 / 3.0, 0.025 * 2.0 / 3.0);
  EXPECT_NEAR(etot0, -0.6167, 0.025 * 2.0 / 3.0);
  EXPECT_LT(max_rel, 0.01);  // issue 4: total energy within 1%
  EXPECT_LT(max_rel, 1e-3);  // with the grad-h softening terms: the fixed-softening level
  EXPECT_GT(ekin_end, 0.1);

  // No NaN anywhere in the last snapshot, and it carries the potentials that were asked for.
  const io::Snapshot& end = run.end;
  EXPECT_EQ(end.particles.size(), n);
  ASSERT_TRUE(end.particles.has(Field::potential));
  for (Field f : end.particles.fields()) {
    // Real, vector and tensor components (integers and pools have none).
    for (int c = 0; c < component_count(info(f).kind); ++c)
      for (double x : end.particles.component(f, c)) ASSERT_TRUE(std::isfinite(x)) << info(f).name;
  }
}

TEST(Evrard, FixedSofteningConservesEnergyToTwoPerMille) {
  const EvrardRun run = run_evrard("0.02");
  const double max_rel = max_energy_error(run.d.at("E_tot"));
  std::printf(
      "Evrard, fixed softening 0.02: %zu particles, %ld steps in %.1f s wall; E_pot(0) "
      "= %.5f; max |dE_tot|/|E_tot(0)| = %.3e; E_kin(0.8) = %.4f\n",
      run.n, run.summary.steps, run.wall, run.d.at("E_pot").front(), max_rel,
      run.d.at("E_kin").back());
  EXPECT_LT(max_rel, 2e-3);
  EXPECT_GT(run.d.at("E_kin").back(), 0.1);
}

}  // namespace
