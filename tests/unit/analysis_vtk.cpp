// analyze vtk: files written through VTK are read back with VTK's own readers
// (vtkXMLUnstructuredGridReader, vtkXMLDataParser) and every field and time compared.
// Tolerance: exact equality; the writer stores doubles and 64-bit integers losslessly
// (zlib is lossless), so any difference is a bug.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sph/analysis/run_files.hpp"
#include "sph/analysis/vtk_export.hpp"
#include "sph/analysis/vtk_read.hpp"
#include "sph/core/error.hpp"
#include "support/particles_fixture.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

io::Snapshot make_snapshot(std::size_t n, std::uint64_t seed, double time) {
  io::Snapshot s;
  s.particles = test::random_particles(n, seed);
  for (Field f : {Field::potential, Field::clump_id, Field::remnant_id, Field::acceleration})
    s.particles.require(f);
  for (std::size_t i = 0; i < n; ++i) {
    s.particles.real(Field::potential)[i] = -1e6 * static_cast<double>(i + 1);
    s.particles.integer(Field::clump_id)[i] = static_cast<std::int64_t>(i % 3);
    s.particles.integer(Field::remnant_id)[i] = static_cast<std::int64_t>(i % 2);
    s.particles.vec(Field::acceleration).y[i] = 0.5 * static_cast<double>(i);
  }
  s.header.time = time;
  return s;
}

void expect_same(const io::Snapshot& s, const analysis::VtkPoints& v) {
  const Particles& p = s.particles;
  ASSERT_EQ(v.points, p.size());
  EXPECT_EQ(v.vertex_cells, p.size());
  const auto x = p.vec(Field::position);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(v.positions[3 * i + static_cast<std::size_t>(c)], x[c][i]);
  std::size_t arrays = 0;
  for (Field f : p.fields()) {
    if (f == Field::position) continue;
    ++arrays;
    const std::string name(info(f).swift_name);
    ASSERT_TRUE(v.point_data.count(name)) << name;
    const auto& a = v.point_data.at(name);
    if (info(f).kind == FieldKind::integer) {
      EXPECT_TRUE(a.integer) << name;
      ASSERT_EQ(a.components, 1);
      for (std::size_t i = 0; i < p.size(); ++i)
        ASSERT_EQ(a.values[i], static_cast<double>(p.integer(f)[i])) << name;
    } else if (info(f).kind == FieldKind::vector3) {
      ASSERT_EQ(a.components, 3) << name;
      for (std::size_t i = 0; i < p.size(); ++i)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(a.values[3 * i + static_cast<std::size_t>(c)], p.vec(f)[c][i]) << name;
    } else {
      ASSERT_EQ(a.components, 1);
      for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(a.values[i], p.real(f)[i]) << name;
    }
  }
  EXPECT_EQ(v.point_data.size(), arrays);
  for (const char* name : {"MaterialIDs", "ClumpIDs", "RemnantIDs", "Velocities", "Potentials"})
    EXPECT_TRUE(v.point_data.count(name)) << name;
}

TEST(AnalysisVtk, RunFolderRoundTripsEveryFieldAndTime) {
  test::TempDir dir;
  const std::filesystem::path run = dir.path() / "out";
  std::filesystem::create_directories(run);
  std::vector<io::Snapshot> snaps;
  const double times[] = {0.0, 12.5, 1.0 / 3.0};
  for (int k = 0; k < 3; ++k) {
    snaps.push_back(make_snapshot(200 + 50 * static_cast<std::size_t>(k),
                                  static_cast<std::uint64_t>(k + 1), times[k]));
    char name[32];
    std::snprintf(name, sizeof name, "snapshot_%04d.h5", k);
    io::write_snapshot((run / name).string(), snaps.back(), {Field::clump_id, Field::remnant_id});
  }
  // Something that is not a snapshot is ignored.
  std::ofstream((run / "diagnostics.tsv").string()) << "step\n";

  const auto files = analysis::snapshot_paths({run.string()});
  ASSERT_EQ(files.size(), 3u);
  const std::string pvd = dir.file("run.pvd");
  analysis::export_run(files, pvd);

  const auto entries = analysis::read_pvd(pvd);
  ASSERT_EQ(entries.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(entries[static_cast<std::size_t>(k)].time, times[k]);
    char name[32];
    std::snprintf(name, sizeof name, "run_%04d.vtu", k);
    EXPECT_EQ(entries[static_cast<std::size_t>(k)].file, name);
    // Compare against the snapshot as read back (the file holds what the reader returns).
    const io::Snapshot again = io::read_snapshot(files[static_cast<std::size_t>(k)]);
    expect_same(again, analysis::read_vtu(dir.file(name)));
  }
  // Only the .pvd, three .vtu and the run folder: no temporaries left behind.
  EXPECT_EQ(dir.entries(), 5u);
}

TEST(AnalysisVtk, FolderWithoutSnapshotsNamesTheFolder) {
  test::TempDir dir;
  try {
    analysis::snapshot_paths({dir.path().string()});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path().string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no snapshots"), std::string::npos);
  }
  EXPECT_THROW(analysis::snapshot_paths({dir.file("missing.h5")}), InputError);
}

TEST(AnalysisVtk, EmptySnapshotFileIsAClearError) {
  test::TempDir dir;
  std::ofstream(dir.file("empty.h5")).close();
  try {
    analysis::export_run({dir.file("empty.h5")}, dir.file("run.pvd"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("run.pvd")));
}

}  // namespace
