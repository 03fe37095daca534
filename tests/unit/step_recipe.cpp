// The step recipe's shared tree and the run in memory (integrator/step_recipe.hpp,
// RunOptions::write_files): both are reorganisations that must change no result, so the
// comparisons are bit for bit (tolerance 0).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sph/core/sfc.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/icgen/evrard.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "support/particles_fixture.hpp"
#include "support/temp_dir.hpp"

namespace sph {
namespace {

Particles sorted_cloud(std::size_t n) {
  Particles p = test::random_particles(n, 7);
  sort_by_morton(p);
  return p;
}

// A neighbour search walking a tree built by someone else (with no radii) finds exactly the
// candidate lists of one that builds its own.
TEST(StepRecipeTree, SharedTreeGivesTheSameCandidates) {
  const Particles p = sorted_cloud(3000);
  const auto x = p.vec(Field::position);
  const auto h = p.real(Field::smoothing_length);
  tree::NeighbourSearch own;
  own.build(x, h, 2.0);
  tree::Octree shared;
  std::vector<std::uint64_t> keys = morton_keys(x, bounding_box(x));
  shared.build(x, keys, {}, 1.0, own.leaf_size());
  tree::NeighbourSearch borrowing;
  borrowing.share_tree(&shared);
  borrowing.build(x, h, 2.0);
  ASSERT_EQ(own.group_count(), borrowing.group_count());
  std::vector<std::uint32_t> a, b, stack;
  for (auto mode : {tree::NeighbourMode::gather, tree::NeighbourMode::symmetric})
    for (std::size_t g = 0; g < own.group_count(); ++g) {
      own.candidates(g, mode, a, stack);
      borrowing.candidates(g, mode, b, stack);
      ASSERT_EQ(a, b) << "group " << g;
    }
}

// Gravity on the step's tree equals gravity on a tree of its own, bit for bit.
TEST(StepRecipeTree, GravityOnTheSharedTreeIsBitForBit) {
  Particles p = sorted_cloud(4000);
  const auto x = std::as_const(p).vec(Field::position);
  const auto m = std::as_const(p).real(Field::mass);
  const auto h = std::as_const(p).real(Field::smoothing_length);
  for (const auto mode : {gravity::GravityMode::tree, gravity::GravityMode::fmm}) {
    gravity::GravityConfig cfg;
    cfg.mode = mode;
    const std::size_t n = p.size();
    std::vector<double> ax(n), ay(n), az(n), phi(n), bx(n), by(n), bz(n), psi(n);
    gravity::compute_gravity(x, m, h, cfg, Vec3Span{ax, ay, az}, phi);
    tree::Octree shared;
    shared.build(x, morton_keys(x, bounding_box(x)), h, 5.0, cfg.leaf_size);  // other radii
    gravity::compute_gravity(x, m, h, cfg, Vec3Span{bx, by, bz}, psi, {}, {}, &shared);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(ax[i], bx[i]) << gravity::describe(cfg) << ", particle " << i;
      ASSERT_EQ(ay[i], by[i]) << i;
      ASSERT_EQ(az[i], bz[i]) << i;
      ASSERT_EQ(phi[i], psi[i]) << i;
    }
  }
}

const char* kEvrardScene = R"([run]
t_end = 0.05
snapshot_every = 0.025
checkpoint_every = 0
[hydro]
kernel = "cubic_spline"
eta = 1.2348
[artificial_viscosity]
[self_gravity]
gravitational_constant = 1.0
write_potential = true
[materials.0]
gamma = 1.6666666666666667
)";

// The closing summary's memory figures (PRODUCT.md, "What every run tells the user"): the
// particle fields' bytes at least those of the fields a snapshot carries (8 bytes per
// component; the run keeps a few more, e.g. rates, at most as many again), the step's tree,
// keys and groups at least the 8-byte Morton key per particle, and a peak resident size that
// holds them.
TEST(StepRecipeRun, SummaryReportsMemory) {
  test::TempDir dir;
  scene::Scene sc = scene::parse_scene(kEvrardScene, "evrard.toml", dir.path().string());
  sc.run.output_dir = dir.file("out");
  icgen::EvrardSpec spec;
  spec.n_side = 10;
  integrator::RunOptions options;
  options.progress = false;
  options.write_files = false;
  io::Snapshot last;
  options.on_output = [&](const io::Snapshot& s) { last = s; };
  const integrator::RunSummary s = integrator::run_scene(sc, icgen::make_evrard(spec), options);
  const std::size_t n = last.particles.size();
  ASSERT_EQ(s.particles, n);
  double written = 0;
  for (Field f : last.particles.fields())
    written += info(f).kind == FieldKind::integer ? 8.0 : 8.0 * component_count(info(f).kind);
  std::printf(
      "memory: fields %.0f B/particle (snapshot's %.0f), structures %.0f B/particle, "
      "peak resident %.1f MB\n",
      s.field_bytes_per_particle, written, s.structure_bytes / static_cast<double>(n),
      s.peak_resident_bytes / 1e6);
  EXPECT_GE(s.field_bytes_per_particle, written);
  EXPECT_LE(s.field_bytes_per_particle, 2 * written);
  EXPECT_GE(s.structure_bytes, 8.0 * static_cast<double>(n));
  EXPECT_GE(s.peak_resident_bytes,
            (s.field_bytes_per_particle + s.structure_bytes / static_cast<double>(n)) *
                static_cast<double>(n));
  EXPECT_EQ(s.pool_bytes, 0.0);
}

// A run in memory hands over exactly the snapshots a run with files writes, and writes none.
TEST(StepRecipeRun, InMemoryEqualsFiles) {
  test::TempDir dir;
  scene::Scene sc = scene::parse_scene(kEvrardScene, "evrard.toml", dir.path().string());
  const std::string files = dir.file("files");
  sc.run.output_dir = files;
  icgen::EvrardSpec spec;
  spec.n_side = 8;
  integrator::RunOptions with_files;
  with_files.progress = false;
  integrator::run_scene(sc, icgen::make_evrard(spec), with_files);

  std::vector<io::Snapshot> memory;
  integrator::RunOptions in_memory = with_files;
  in_memory.write_files = false;
  in_memory.on_output = [&](const io::Snapshot& s) { memory.push_back(s); };
  sc.run.output_dir = dir.file("memory");
  integrator::run_scene(sc, icgen::make_evrard(spec), in_memory);
  EXPECT_FALSE(std::filesystem::exists(dir.file("memory")));

  ASSERT_EQ(memory.size(), 3u);  // t = 0, 0.025, 0.05
  for (std::size_t k = 0; k < memory.size(); ++k) {
    char name[48];
    std::snprintf(name, sizeof name, "/snapshot_%04zu.h5", k);
    const io::Snapshot file = io::read_snapshot(files + name);
    const Particles& a = file.particles;
    const Particles& b = memory[k].particles;
    EXPECT_EQ(file.header.time, memory[k].header.time);
    ASSERT_EQ(a.fields(), b.fields()) << "snapshot " << k;
    for (Field f : a.fields()) {
      if (info(f).kind == FieldKind::integer) {
        for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.integer(f)[i], b.integer(f)[i]);
        continue;
      }
      for (int c = 0; c < component_count(info(f).kind); ++c)
        for (std::size_t i = 0; i < a.size(); ++i)
          ASSERT_EQ(a.component(f, c)[i], b.component(f, c)[i]) << info(f).name << " " << i;
    }
  }
}

}  // namespace
}  // namespace sph
