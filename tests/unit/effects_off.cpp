// An absent effect costs nothing (issue 4: "A scene without a self_gravity section runs no
// gravity code and allocates no gravity fields; a test shows it"; scene.hpp: absent section =
// effect off). Shown from a run's own outputs:
//  - no [self_gravity]: no Potentials in any snapshot (snapshot 0 included), E_pot = 0 and the
//    gravity phase's wall time t_gravity = 0 in every diagnostics row (the phase timer runs
//    only around the gravity call, so 0 s means it never ran);
//  - [self_gravity] without write_potential: gravity runs (E_pot < 0, t_gravity > 0) but the
//    snapshots leave the potential out; with write_potential = true every snapshot, snapshot 0
//    included, carries Potentials, and 1/2 sum m Phi from it is the diagnostics' E_pot;
//  - no [hydro] (pure N-body): snapshots hold no density, pressure, sound speed or internal
//    energy, and E_int = 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sph/icgen/test_problems.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/diagnostics_columns.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

using test::read_diagnostics;

std::vector<std::string> snapshots(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().rfind("snapshot_", 0) == 0) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

const char* kHydro = R"([run]
t_end = 0.01
snapshot_every = 0.005
checkpoint_every = 0
[hydro]
kernel = "cubic_spline"
eta = 1.2348
[artificial_viscosity]
alpha = 1.0
beta = 2.0
)";

struct RunOutput {
  std::map<std::string, std::vector<double>> diagnostics;
  std::vector<std::string> snapshots;
};

RunOutput run(const std::string& scene_text, io::Snapshot ic, const test::TempDir& dir) {
  scene::Scene scene = scene::parse_scene(scene_text, "effects.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  integrator::RunOptions opt;
  opt.progress = false;
  integrator::run_scene(scene, std::move(ic), opt);
  return {read_diagnostics(scene.run.output_dir + "/diagnostics.tsv"),
          snapshots(scene.run.output_dir)};
}

io::Snapshot cloud(std::size_t n) {
  icgen::RandomCloudSpec spec;
  spec.particles = n;
  spec.speed = 0.1;
  return icgen::make_random_cloud(spec);
}

TEST(EffectsOff, NoSelfGravitySectionRunsAndAllocatesNoGravity) {
  test::TempDir dir;
  const RunOutput r = run(kHydro, cloud(300), dir);
  ASSERT_GE(r.snapshots.size(), 2u);  // snapshot 0, t = 0.005, t = 0.01
  for (const auto& f : r.snapshots) {
    const io::Snapshot s = io::read_snapshot(f);
    EXPECT_FALSE(s.particles.has(Field::potential)) << f;
    EXPECT_TRUE(s.particles.has(Field::density)) << f;
  }
  ASSERT_GE(r.diagnostics.at("E_pot").size(), 2u);
  for (double e : r.diagnostics.at("E_pot")) EXPECT_EQ(e, 0.0);
  for (double t : r.diagnostics.at("t_gravity")) EXPECT_EQ(t, 0.0);
  double t_density = 0;
  for (double t : r.diagnostics.at("t_density")) t_density += t;
  EXPECT_GT(t_density, 0.0);  // the timer columns do record the phases that run
}

TEST(EffectsOff, PotentialWrittenOnlyWhenAsked) {
  const std::string gravity = "[self_gravity]\nmode = \"direct\"\ngravitational_constant = 1.0\n";
  {
    test::TempDir dir;
    const RunOutput r = run(std::string(kHydro) + gravity, cloud(300), dir);
    for (const auto& f : r.snapshots)
      EXPECT_FALSE(io::read_snapshot(f).particles.has(Field::potential)) << f;
    for (double e : r.diagnostics.at("E_pot")) EXPECT_LT(e, 0.0);
    double t_gravity = 0;
    for (double t : r.diagnostics.at("t_gravity")) t_gravity += t;
    EXPECT_GT(t_gravity, 0.0);
  }
  {
    test::TempDir dir;
    const RunOutput r =
        run(std::string(kHydro) + gravity + "write_potential = true\n", cloud(300), dir);
    ASSERT_GE(r.snapshots.size(), 2u);
    EXPECT_NE(r.snapshots.front().find("snapshot_0000.h5"), std::string::npos);
    for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
      const io::Snapshot s = io::read_snapshot(r.snapshots[k]);
      ASSERT_TRUE(s.particles.has(Field::potential)) << r.snapshots[k];
      const auto phi = s.particles.real(Field::potential);
      const auto m = s.particles.real(Field::mass);
      double e = 0;
      for (std::size_t i = 0; i < phi.size(); ++i) {
        EXPECT_LT(phi[i], 0.0);
        e += 0.5 * m[i] * phi[i];
      }
      if (k == 0) {  // snapshot 0 is the diagnostics' first row
        EXPECT_NEAR(e, r.diagnostics.at("E_pot").front(), 1e-12 * std::abs(e));
      }
    }
  }
}

TEST(EffectsOff, PureNbodyHasNoHydroFields) {
  io::Snapshot full = cloud(200);
  io::Snapshot ic;
  ic.particles = Particles(full.particles.size());
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::particle_id}) {
    ic.particles.require(f);
    if (info(f).kind == FieldKind::vector3) {
      for (int c = 0; c < 3; ++c)
        std::copy(full.particles.vec(f)[c].begin(), full.particles.vec(f)[c].end(),
                  ic.particles.vec(f)[c].begin());
    } else if (info(f).kind == FieldKind::real) {
      std::copy(full.particles.real(f).begin(), full.particles.real(f).end(),
                ic.particles.real(f).begin());
    } else {
      std::copy(full.particles.integer(f).begin(), full.particles.integer(f).end(),
                ic.particles.integer(f).begin());
    }
  }
  // An IC's derived fields that no effect of this scene updates must not be written again as
  // current (issue 25, item 11): a Density and a Temperature given here are dropped.
  for (Field stale : {Field::density, Field::temperature}) {
    ic.particles.require(stale);
    for (double& x : ic.particles.real(stale)) x = 123.0;
  }
  test::TempDir dir;
  const RunOutput r = run(R"([run]
t_end = 0.01
snapshot_every = 0.005
checkpoint_every = 0
[self_gravity]
mode = "tree"
softening = 0.01
gravitational_constant = 1.0
write_potential = true
)",
                          std::move(ic), dir);
  ASSERT_GE(r.snapshots.size(), 2u);
  for (const auto& f : r.snapshots) {
    io::ReadOptions ro;
    ro.required = {Field::position, Field::velocity, Field::mass, Field::particle_id};
    const io::Snapshot s = io::read_snapshot(f, ro);
    for (Field absent : {Field::density, Field::pressure, Field::sound_speed,
                         Field::internal_energy, Field::smoothing_length, Field::temperature})
      EXPECT_FALSE(s.particles.has(absent)) << f << ": " << info(absent).swift_name;
    EXPECT_TRUE(s.particles.has(Field::potential)) << f;
  }
  for (double e : r.diagnostics.at("E_int")) EXPECT_EQ(e, 0.0);
  for (double t : r.diagnostics.at("t_density")) EXPECT_EQ(t, 0.0);
  for (double t : r.diagnostics.at("t_forces")) EXPECT_EQ(t, 0.0);
  for (double e : r.diagnostics.at("E_pot")) EXPECT_LT(e, 0.0);
}

}  // namespace
