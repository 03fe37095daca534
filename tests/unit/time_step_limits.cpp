// What set each step (integrator::StepLimit, RunSummary::steps_limited_by, the "steps set
// by" line of sphrun's summary). Exact checks: each criterion's global minimum equals a serial
// minimum over the particles, their minimum is the global step, the counts add up to the
// steps taken, and a step cap far below every criterion sets every step but those shortened to
// land on output times.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "sph/icgen/test_problems.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/integrator/time_step.hpp"
#include "sph/scene/scene.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;
using integrator::StepLimit;

TEST(TimeStepLimits, EachCriterionsMinimumIsExact) {
  const std::size_t n = 5000;
  Particles p(n);
  for (Field f : {Field::smoothing_length, Field::signal_velocity, Field::acceleration,
                  Field::internal_energy, Field::internal_energy_rate, Field::pressure,
                  Field::density})
    p.require(f);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    p.real(Field::smoothing_length)[i] = u(rng);
    p.real(Field::signal_velocity)[i] = u(rng);
    p.vec(Field::acceleration).x[i] = u(rng);
    p.real(Field::internal_energy)[i] = u(rng);
    p.real(Field::internal_energy_rate)[i] = u(rng) - 0.5;
    p.real(Field::pressure)[i] = u(rng);
    p.real(Field::density)[i] = u(rng);
  }
  const integrator::TimeStepCriteria c;
  const integrator::CriterionSteps g = integrator::global_criteria(p, c, true);
  double cfl = std::numeric_limits<double>::infinity(), acc = cfl, energy = cfl;
  for (std::size_t i = 0; i < n; ++i) {
    const integrator::CriterionSteps d = integrator::particle_criteria(p, i, c, true);
    cfl = std::min(cfl, d.cfl);
    acc = std::min(acc, d.acceleration);
    energy = std::min(energy, d.energy);
    EXPECT_EQ(integrator::particle_time_step(p, i, c, true), d.min());
  }
  EXPECT_EQ(g.cfl, cfl);
  EXPECT_EQ(g.acceleration, acc);
  EXPECT_EQ(g.energy, energy);
  EXPECT_EQ(integrator::global_time_step(p, c, true), std::min({cfl, acc, energy}));
  EXPECT_TRUE(std::isinf(integrator::global_criteria(p, c, false).min()));  // no hydro
}

integrator::RunSummary run_cloud(const std::string& run_keys, const test::TempDir& dir) {
  const std::string text = "[run]\ncheckpoint_every = 0\n" + run_keys +
                           "[hydro]\nkernel = \"cubic_spline\"\neta = 1.2348\n"
                           "[artificial_viscosity]\nalpha = 1.0\nbeta = 2.0\n";
  scene::Scene scene = scene::parse_scene(text, "limits.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  icgen::RandomCloudSpec spec;
  spec.particles = 300;
  spec.speed = 0.1;
  integrator::RunOptions opt;
  opt.progress = false;
  return integrator::run_scene(scene, icgen::make_random_cloud(spec), opt);
}

long total(const integrator::RunSummary& s) {
  long t = 0;
  for (const long k : s.steps_limited_by) t += k;
  return t;
}

long count(const integrator::RunSummary& s, StepLimit why) {
  return s.steps_limited_by[static_cast<std::size_t>(why)];
}

TEST(TimeStepLimits, CountsAddUpAndNameTheCriteria) {
  test::TempDir dir;
  const integrator::RunSummary s = run_cloud("t_end = 0.1\nsnapshot_every = 0.1\n", dir);
  ASSERT_GT(s.steps, 2);
  EXPECT_EQ(total(s), s.steps);
  EXPECT_EQ(count(s, StepLimit::gravity), 0);  // no [self_gravity]
  EXPECT_EQ(count(s, StepLimit::dt_max), 0);   // dt_max not set
  EXPECT_GT(count(s, StepLimit::cfl) + count(s, StepLimit::acceleration) +
                count(s, StepLimit::energy),
            0);
}

TEST(TimeStepLimits, AStepCapBelowEveryCriterionSetsTheSteps) {
  test::TempDir dir;
  // 1e-5 s against CFL steps above 1e-3 s for this cloud: 200 steps, every one set by the cap
  // except where a step is shortened to land on t = 0.001 and t = 0.002 (two at most, and
  // rounding may make a capped step land there too).
  const integrator::RunSummary s =
      run_cloud("t_end = 0.002\nsnapshot_every = 0.001\ndt_max = 1e-5\n", dir);
  EXPECT_EQ(total(s), s.steps);
  EXPECT_GE(s.steps, 200);
  EXPECT_EQ(count(s, StepLimit::cfl) + count(s, StepLimit::acceleration) +
                count(s, StepLimit::energy),
            0);
  EXPECT_LE(count(s, StepLimit::output), 2);
  EXPECT_GE(count(s, StepLimit::dt_max), s.steps - 2);
}

}  // namespace
