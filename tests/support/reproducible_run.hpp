#pragma once
// The reproducibility guarantee of a run (docs/ARCHITECTURE.md): the same scene gives the same
// bits on 1 and on 2 threads, and a run stopped half-way (a checkpoint after every step) and
// resumed gives the uninterrupted run's bits. One check for every effect's tests.
#include <gtest/gtest.h>
#include <omp.h>

#include <string>

#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/bitwise.hpp"

namespace sph::test {

/// `make(name)` gives the scene writing into a folder of that name (fresh each call); `ic` its
/// initial conditions. The last snapshots are compared whole: time, fields and bytes. Returns the
/// uninterrupted one-thread run's last snapshot, for the caller to check that the comparison
/// covered what it means to test.
template <class MakeScene>
io::Snapshot expect_thread_and_resume_reproducible(MakeScene make, const io::Snapshot& ic) {
  integrator::RunOptions opt;
  opt.progress = false;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const scene::Scene one = make("one");
  const auto full = integrator::run_scene(one, ic, opt);
  omp_set_num_threads(2);
  const scene::Scene two = make("two");
  integrator::run_scene(two, ic, opt);
  omp_set_num_threads(saved);
  io::Snapshot end1 = icgen::last_snapshot(one.run.output_dir);
  expect_same_bits(end1, icgen::last_snapshot(two.run.output_dir), "1 vs 2 threads");
  EXPECT_GT(full.steps, 6) << "too short a run to stop half-way";
  scene::Scene part = make("parts");
  part.run.checkpoint_every = 1e-9;
  part.run.max_steps = full.steps / 2;
  integrator::run_scene(part, ic, opt);
  part.run.max_steps = 0;
  integrator::RunOptions ropt = opt;
  ropt.resume_dir = part.run.output_dir;
  const auto second = integrator::resume_scene(part, ropt);
  EXPECT_EQ(second.steps, full.steps);
  expect_same_bits(end1, icgen::last_snapshot(part.run.output_dir), "resumed");
  return end1;
}

}  // namespace sph::test
