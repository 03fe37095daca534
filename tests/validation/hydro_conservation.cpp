// Linear and angular momentum in a random cloud (issue 3): the pair forces of the grad-h
// momentum equation and of Monaghan's viscosity are antisymmetric and central, so the
// kick-drift-kick leapfrog conserves both to round-off. Random masses, velocities and
// internal energies, open boundary (sph/icgen/test_problems.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/temp_dir.hpp"

namespace {

const char* kScene = R"([run]
t_end = 0.05
dt_max = 0.002
dimension = 3
checkpoint_every = 0
[hydro]
kernel = "wendland_c2"
eta = 1.487
cfl = 0.2
[artificial_viscosity]
alpha = 1.0
beta = 2.0
balsara = true
[artificial_conductivity]
alpha_u = 1.0
[materials.0]
gamma = 1.4
)";

struct Moments {
  std::array<double, 3> p{}, L{};
  double p_scale = 0, L_scale = 0;
};

Moments moments(const sph::io::Snapshot& s) {
  const auto& q = s.particles;
  const auto x = q.vec(sph::Field::position);
  const auto v = q.vec(sph::Field::velocity);
  const auto m = q.real(sph::Field::mass);
  Moments r;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double px = m[i] * v.x[i], py = m[i] * v.y[i], pz = m[i] * v.z[i];
    r.p[0] += px;
    r.p[1] += py;
    r.p[2] += pz;
    r.L[0] += x.y[i] * pz - x.z[i] * py;
    r.L[1] += x.z[i] * px - x.x[i] * pz;
    r.L[2] += x.x[i] * py - x.y[i] * px;
    const double speed = std::sqrt(v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i]);
    const double rad = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    r.p_scale += m[i] * speed;
    r.L_scale += m[i] * speed * rad;
  }
  return r;
}

TEST(HydroConservation, RandomCloudMomentumAndAngularMomentumToRoundOff) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "cloud.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::icgen::RandomCloudSpec spec;
  spec.particles = 1000;
  spec.seed = 7;
  const sph::io::Snapshot ic = sph::icgen::make_random_cloud(spec);
  const Moments m0 = moments(ic);
  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto summary = sph::integrator::run_scene(scene, ic, opt);
  const Moments m1 = moments(sph::icgen::last_snapshot(scene.run.output_dir));
  double dp = 0, dL = 0;
  for (int c = 0; c < 3; ++c) {
    dp = std::max(dp, std::abs(m1.p[c] - m0.p[c]));
    dL = std::max(dL, std::abs(m1.L[c] - m0.L[c]));
  }
  std::printf("random cloud, %zu particles, %ld steps: |dp|/sum m|v| = %.2e, |dL|/sum m|v|r = "
              "%.2e (run's own drift: %.2e, %.2e)\n",
              ic.particles.size(), summary.steps, dp / m0.p_scale, dL / m0.L_scale,
              summary.momentum_drift, summary.angular_momentum_drift);
  ASSERT_GT(summary.steps, 10);
  // Round-off: each of the N = 1000 terms carries a relative error ~1e-16 per step; summed
  // over a few tens of steps the residue stays below 1e-13 of sum m|v| (Phantom: 7e-15 in a
  // single Sedov run, VALIDATION.md).
  EXPECT_LT(dp / m0.p_scale, 1e-13);
  EXPECT_LT(dL / m0.L_scale, 1e-13);
}

}  // namespace
