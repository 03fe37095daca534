// Momentum conservation of runs with tree gravity (issue 4: "Momentum conservation with tree
// gravity to a stated bound").
//
// Direct summation sums equal and opposite pair forces (gravity.hpp), so total momentum is
// conserved to round-off: |dp| / (sum m|v|) below 1e-12. The tree is not pairwise symmetric:
// a sink takes a node's multipole where the node's particles may see the sink's particles one
// by one, so sum_i m_i a_i = sum_i m_i da_i (da the force error). By the triangle inequality
//   |dp(t)| <= t * sum_i m_i |da_i| ~ t * eps * sum_i m_i |a_i|,
// with eps the mass-weighted mean relative force error, below its RMS value 1e-3 at theta = 0.5
// with quadrupoles (tests/validation/gravity.cpp, the bound). So the bound stated and
// tested is |dp(t)| / (t sum_i m_i |a_i|) <= 1e-3: the fraction of the gravitational impulse
// that fails to cancel. Errors of different particles partly cancel, so the measured fraction is
// well below it. Set-up: pure N-body (no [hydro]), a random cloud of 3000 particles in the unit
// sphere (masses +-50%, G = M = 1), fixed softening 0.02, 40 steps of dt = 2.5e-3 (t = 0.1,
// about 0.1 free-fall time), and the same with [hydro] (gravity and pressure together, kernel
// softening) over the same span.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

struct Momentum {
  double dp = 0;       ///< |p(t_end) - p(0)|
  double impulse = 0;  ///< t * sum m |a(0)|
  double drift = 0;    ///< RunSummary::momentum_drift (relative to sum m|v|)
  double wall = 0;
  long steps = 0;
};

std::array<double, 3> momentum(const Particles& p) {
  std::array<double, 3> s{0, 0, 0};
  const auto m = p.real(Field::mass);
  const auto v = p.vec(Field::velocity);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int c = 0; c < 3; ++c) s[static_cast<std::size_t>(c)] += m[i] * v[c][i];
  return s;
}

Momentum run_cloud(const std::string& gravity, bool hydro) {
  test::TempDir dir;
  std::string text = "[run]\nt_end = 0.1\ndt_max = 0.0025\ncheckpoint_every = 0\n" + gravity;
  if (hydro)
    text +=
        "[hydro]\nkernel = \"cubic_spline\"\neta = 1.2348\n"
        "[artificial_viscosity]\nalpha = 1.0\nbeta = 2.0\n";
  scene::Scene scene = scene::parse_scene(text, "momentum.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  icgen::RandomCloudSpec spec;
  spec.particles = 3000;
  spec.speed = 0.1;
  spec.u = 0.05;
  io::Snapshot ic = icgen::make_random_cloud(spec);
  const auto p0 = momentum(ic.particles);
  integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = integrator::run_scene(scene, std::move(ic), opt);
  Momentum r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = summary.steps;
  r.drift = summary.momentum_drift;
  const io::Snapshot first = io::read_snapshot(scene.run.output_dir + "/snapshot_0000.h5");
  const io::Snapshot end = icgen::last_snapshot(scene.run.output_dir);
  const auto p1 = momentum(end.particles);
  double dp2 = 0;
  for (std::size_t c = 0; c < 3; ++c) dp2 += (p1[c] - p0[c]) * (p1[c] - p0[c]);
  r.dp = std::sqrt(dp2);
  const auto a = first.particles.vec(Field::acceleration);
  const auto m = first.particles.real(Field::mass);
  double sum = 0;
  for (std::size_t i = 0; i < first.particles.size(); ++i)
    sum += m[i] * std::sqrt(a.x[i] * a.x[i] + a.y[i] * a.y[i] + a.z[i] * a.z[i]);
  r.impulse = end.header.time * sum;
  return r;
}

const char* kTree =
    "[self_gravity]\nmode = \"tree\"\nopening_angle = 0.5\nsoftening = 0.02\n"
    "gravitational_constant = 1.0\n";
const char* kDirect =
    "[self_gravity]\nmode = \"direct\"\nsoftening = 0.02\ngravitational_constant = 1.0\n";

TEST(GravityRuns, TreeMomentumWithinForceErrorBound) {
  const Momentum tree = run_cloud(kTree, false);
  const Momentum direct = run_cloud(kDirect, false);
  std::printf(
      "N-body cloud, 3000 particles, %ld steps: tree |dp| / (t sum m|a|) = %.2e "
      "(bound 1e-3), drift vs sum m|v| %.2e, %.2f s wall; direct %.2e, drift %.2e, "
      "%.2f s wall\n",
      tree.steps, tree.dp / tree.impulse, tree.drift, tree.wall, direct.dp / direct.impulse,
      direct.drift, direct.wall);
  EXPECT_LT(tree.dp / tree.impulse, 1e-3);
  EXPECT_GT(tree.dp / tree.impulse, direct.dp / direct.impulse);  // the tree's asymmetry shows
  EXPECT_LT(direct.drift, 1e-12);
}

// The fmm's cell-cell forces are mutual and antisymmetric (sph/gravity/expansion.hpp): a run
// conserves momentum to round-off, as direct summation does (the same 1e-12), with the scene
// keys of the fmm (mode, expansion_order, opening_angle, leaf_cell_size) read from the scene.
TEST(GravityRuns, FmmMomentumToRoundOff) {
  const Momentum fmm = run_cloud(
      "[self_gravity]\nmode = \"fmm\"\nexpansion_order = 3\nopening_angle = 0.6\n"
      "leaf_cell_size = 32\nsoftening = 0.02\ngravitational_constant = 1.0\n",
      false);
  const Momentum tree = run_cloud(kTree, false);
  std::printf(
      "N-body cloud, 3000 particles, %ld steps: fmm |dp| / (t sum m|a|) = %.2e, drift "
      "vs sum m|v| %.2e, %.2f s wall (tree %.2e)\n",
      fmm.steps, fmm.dp / fmm.impulse, fmm.drift, fmm.wall, tree.dp / tree.impulse);
  EXPECT_LT(fmm.drift, 1e-12);
  EXPECT_LT(fmm.dp / fmm.impulse, 1e-3 * tree.dp / tree.impulse);
}

TEST(GravityRuns, TreeMomentumWithHydro) {
  const Momentum tree = run_cloud(
      "[self_gravity]\nmode = \"tree\"\nopening_angle = 0.5\nsoftening = \"kernel\"\n"
      "gravitational_constant = 1.0\n",
      true);
  std::printf(
      "hydro + tree gravity cloud, 3000 particles, %ld steps: |dp| / (t sum m|a|) = "
      "%.2e (bound 1e-3), drift vs sum m|v| %.2e, %.2f s wall\n",
      tree.steps, tree.dp / tree.impulse, tree.drift, tree.wall);
  EXPECT_LT(tree.dp / tree.impulse, 1e-3);
}

}  // namespace
