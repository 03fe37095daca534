// Monaghan's (2000) artificial stress against the tensile instability (issue 21), with R from
// the kernel-smoothed stress (physics/strength/strength.cpp). From each particle's own stress,
// as before 2026-12-25, Gray et al.'s epsilon = 0.3 sped the instability up at eta 1.5: R
// followed the pressure's response to the lattice's shortest waves and reweighted its force
// until a bulk-modulus-scale mode grew (docs/analysis/artificial_stress_dispersion.py, which
// reproduces the measured ordering).
//
// 1. A periodic 2D basalt box, 24 x 24, in uniform tension (rho = 0.999 rho0: P = -27 MPa),
//    Wendland C2 at eta 1.5, velocity noise of 1e-4 m/s. Without the term the tensile
//    instability grows the RMS speed 4800-fold in 12 sound crossings (asserted above 100-fold,
//    so that the case keeps its teeth); with epsilon = 0.3 it must stay within 10x of the
//    start (measured 3.4x; the own-stress R of before reached 3e4x). Linear theory leaves a
//    slow residual growth at k = (pi, 0) (the script above): the bound is on 12 crossings.
// 2. The 0.5 m free-free basalt plate of tests/stability/elastic_plate.cpp with epsilon = 0.3,
//    4 periods at CFL 0.3: the bending mode's amplitude within 5% of its start (measured
//    0.979; the own-stress R of before lost 10%, 0.903) and the energy at every output below
//    5e-3 (measured 1.5e-3), the bounds of the plate's test without the term.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "sph/icgen/lattice.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/basalt_body.hpp"
#include "support/elastic_plate.hpp"

namespace {

// The box's RMS speed after `crossings` sound crossings, over its initial RMS speed.
double tension_box_growth(double artificial_stress, double crossings) {
  const std::size_t n = 24;
  const double dx = 0.01, L = n * dx;
  const auto pts = sph::icgen::cubic_lattice({{0, 0, 0}, {n, n, 0}, dx});
  sph::io::Snapshot ic = sph::test::basalt_body(pts, 1 / (dx * dx), 1.5, 2, 2700 * (1 - 1e-3));
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 1e-4);
  auto v = ic.particles.vec(sph::Field::velocity);
  for (std::size_t i = 0; i < pts.size(); ++i) v.x[i] = noise(rng), v.y[i] = noise(rng);
  const double crossing = L / 3150.0;  // basalt's bulk sound speed
  char text[512];
  std::snprintf(text, sizeof text,
                "[run]\nt_end = %.17g\nsnapshot_every = %.17g\ndimension = 2\n"
                "checkpoint_every = 0\n[box]\nperiodic = [%g, %g, 1.0]\n[hydro]\n"
                "kernel = \"wendland_c2\"\neta = 1.5\ncfl = 0.2\n"
                "density_estimate = \"continuity\"\n[strength]\nartificial_stress = %g\n",
                crossings * crossing, crossings * crossing, L, L, artificial_stress);
  const sph::scene::Scene scene = sph::scene::parse_scene(text, "box.toml", ".");
  std::vector<double> rms;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  opt.write_files = false;
  opt.on_output = [&](const sph::io::Snapshot& s) {
    const auto u = s.particles.vec(sph::Field::velocity);
    double sum = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) sum += u.x[i] * u.x[i] + u.y[i] * u.y[i];
    rms.push_back(std::sqrt(sum / static_cast<double>(s.particles.size())));
  };
  sph::integrator::run_scene(scene, ic, opt);
  const double growth = rms.back() / rms.front();
  std::printf("tension box, artificial stress %g: RMS speed x%.3g after %g sound crossings\n",
              artificial_stress, growth, crossings);
  return growth;
}

TEST(ArtificialStress, HoldsTheTensileInstabilityThatGrowsWithoutIt) {
  EXPECT_GT(tension_box_growth(0.0, 12), 100.0);
  EXPECT_LT(tension_box_growth(0.3, 12), 10.0);
}

TEST(ArtificialStress, LeavesTheElasticPlateBending) {
  sph::test::PlateSpec spec;
  spec.length = 0.5;
  spec.periods = 4.0;
  spec.cfl = 0.3;
  spec.artificial_stress = 0.3;
  const sph::test::PlateRun r = sph::test::run_plate(spec);
  EXPECT_NEAR(r.amplitude_ratio, 1.0, 0.05);
  EXPECT_LT(r.energy, 5e-3);
}

}  // namespace
