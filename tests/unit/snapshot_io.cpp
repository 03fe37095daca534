// Snapshot I/O in SWIFT's layout: bit-identical round trips (file and in-memory image),
// SWIFT IC names written by another tool (h5py), unit conversion, and every bad-input case
// of issue 2 with its own message and no output left behind; pools (the flaw thresholds):
// round trips, SWIFT's layouts without FirstFlawIndices, and each refused index or value.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/eos/material_ids.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"
#include "support/particles_fixture.hpp"
#include "support/temp_dir.hpp"

namespace sph::io {
namespace {

Snapshot sample_snapshot(std::size_t n = 257) {
  Snapshot s;
  s.particles = test::random_particles(n);
  s.header.time = 1234.5;
  s.header.box_size = {1e7, 2e7, 3e7};
  s.header.periodic = true;
  s.parameters = {{"hydro:kernel", "wendland_c2"}, {"run:t_end", "0.2"}};
  return s;
}

void expect_identical(const Snapshot& a, const Snapshot& b) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  ASSERT_EQ(a.particles.fields(), b.particles.fields());
  for (Field f : a.particles.fields()) {
    const FieldInfo& fi = info(f);
    const std::size_t n = a.particles.size();
    if (fi.kind == FieldKind::integer) {
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(a.particles.integer(f)[i], b.particles.integer(f)[i]) << fi.name;
    } else if (fi.kind == FieldKind::pool) {  // its own length
      const auto va = a.particles.pool(f), vb = b.particles.pool(f);
      ASSERT_EQ(va.size(), vb.size()) << fi.name;
      // (memcmp of an empty pool's null data is undefined even for 0 bytes: UBSan.)
      if (!va.empty()) {
        ASSERT_EQ(0, std::memcmp(va.data(), vb.data(), va.size_bytes())) << fi.name;
      }
    } else {
      for (int c = 0; c < component_count(fi.kind); ++c) {
        const auto va = a.particles.component(f, c), vb = b.particles.component(f, c);
        // Bit-identical: compare the representation, not a tolerance.
        ASSERT_EQ(0, std::memcmp(va.data(), vb.data(), n * sizeof(double))) << fi.name;
      }
    }
  }
  EXPECT_EQ(a.header.time, b.header.time);
  EXPECT_EQ(a.header.box_size, b.header.box_size);
  EXPECT_EQ(a.header.periodic, b.header.periodic);
  EXPECT_EQ(a.parameters, b.parameters);
}

TEST(SnapshotIO, FileRoundTripIsBitIdentical) {
  test::TempDir dir;
  const Snapshot s = sample_snapshot();
  write_snapshot(dir.file("snap.h5"), s);
  expect_identical(s, read_snapshot(dir.file("snap.h5")));
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left behind
}

TEST(SnapshotIO, MemoryImageRoundTripIsBitIdentical) {
  const Snapshot s = sample_snapshot();
  expect_identical(s, snapshot_from_bytes(snapshot_to_bytes(s), "image"));
}

TEST(SnapshotIO, OnlyWrittenFieldsAreWritten) {
  Snapshot s = sample_snapshot(10);
  s.particles.require(Field::grad_h);  // internal scratch field, not in snapshots
  const Snapshot back = snapshot_from_bytes(snapshot_to_bytes(s), "image");
  EXPECT_FALSE(back.particles.has(Field::grad_h));
  EXPECT_FALSE(back.particles.has(Field::potential));
}

// HDF5 stamps each object header with its creation and modification times unless told not
// to: two writes of one snapshot a second apart then differed in 9 bytes (which made the
// FailedWriteKeepsExistingOutput check below fail now and then). The writer turns them off.
TEST(SnapshotIO, FilesCarryNoClockTimes) {
  test::TempDir dir;
  write_snapshot(dir.file("snap.h5"), sample_snapshot(10));
  hid_t f = H5Fopen(dir.file("snap.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* name : {"/Header", "/PartType0", "/PartType0/Coordinates", "/PartType0/Masses",
                           "/PartType0/ParticleIDs", "/PartType0/MaterialIDs"}) {
    H5O_info_t info;
    ASSERT_GE(H5Oget_info_by_name2(f, name, &info, H5O_INFO_TIME, H5P_DEFAULT), 0) << name;
    EXPECT_EQ(info.ctime, 0) << name;
    EXPECT_EQ(info.mtime, 0) << name;
  }
  H5Fclose(f);
}

TEST(SnapshotIO, WritesSwiftHeaderAndUnits) {
  test::TempDir dir;
  write_snapshot(dir.file("snap.h5"), sample_snapshot(10));
  hid_t f = H5Fopen(dir.file("snap.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  long long counts[6] = {};
  hid_t a = H5Aopen_by_name(f, "/Header", "NumPart_Total", H5P_DEFAULT, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_LLONG, counts);
  H5Aclose(a);
  EXPECT_EQ(counts[0], 10);
  double u_l = 0;
  a = H5Aopen_by_name(f, "/Units", "Unit length in cgs (U_L)", H5P_DEFAULT, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_DOUBLE, &u_l);
  H5Aclose(a);
  EXPECT_EQ(u_l, 100.0);  // SI metre in cm
  for (const char* name :
       {"Coordinates", "Velocities", "Masses", "SmoothingLengths", "InternalEnergies", "Densities",
        "Pressures", "ParticleIDs", "MaterialIDs"}) {
    EXPECT_GT(H5Lexists(f, (std::string("/PartType0/") + name).c_str(), H5P_DEFAULT), 0) << name;
  }
  // SWIFT's IC reader looks for the singular names: they are there too (hard links).
  for (const char* name : {"SmoothingLength", "InternalEnergy", "Density", "Pressure"})
    EXPECT_GT(H5Lexists(f, (std::string("/PartType0/") + name).c_str(), H5P_DEFAULT), 0) << name;
  // MaterialIDs are 32-bit integers, as SWIFT writes and reads them.
  hid_t d = H5Dopen2(f, "/PartType0/MaterialIDs", H5P_DEFAULT);
  hid_t t = H5Dget_type(d);
  EXPECT_EQ(H5Tget_size(t), 4u);
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);
}

// A SWIFT/WoMa-style IC written by h5py, with the IC names and in cgs units.
TEST(SnapshotIO, ReadsSwiftIcWrittenByH5py) {
  test::TempDir dir;
  const std::string path = dir.file("woma_ic.hdf5");
  const std::string script = dir.file("make_ic.py");
  std::ofstream(script) << R"PY(import sys, h5py, numpy as np
n = 50
with h5py.File(sys.argv[1], "w") as f:
    h = f.create_group("Header")
    h.attrs["BoxSize"] = 1e10
    h.attrs["NumPart_Total"] = [n, 0, 0, 0, 0, 0]
    h.attrs["NumPart_Total_HighWord"] = [0] * 6
    h.attrs["NumPart_ThisFile"] = [n, 0, 0, 0, 0, 0]
    h.attrs["Time"] = 0.0
    h.attrs["NumFilesPerSnapshot"] = 1
    h.attrs["MassTable"] = [0.0] * 6
    h.attrs["Flag_Entropy_ICs"] = 0
    h.attrs["Dimension"] = 3
    u = f.create_group("Units")
    u.attrs["Unit mass in cgs (U_M)"] = 1.0
    u.attrs["Unit length in cgs (U_L)"] = 1.0
    u.attrs["Unit time in cgs (U_t)"] = 1.0
    u.attrs["Unit current in cgs (U_I)"] = 1.0
    u.attrs["Unit temperature in cgs (U_T)"] = 1.0
    g = f.create_group("PartType0")
    i = np.arange(n)
    g.create_dataset("Coordinates", data=np.stack([i * 100.0, i * 200.0, i * 300.0], 1))
    g.create_dataset("Velocities", data=np.ones((n, 3), dtype=np.float32) * 1e5)
    g.create_dataset("Masses", data=np.full(n, 1e23))
    g.create_dataset("SmoothingLength", data=np.full(n, 5e7))
    g.create_dataset("InternalEnergy", data=np.full(n, 1e10))
    g.create_dataset("Density", data=np.full(n, 3.0))
    g.create_dataset("ParticleIDs", data=(i + 1).astype(np.uint64))
    g.create_dataset("MaterialIDs", data=np.where(i % 2 == 0, 400, 401).astype(np.int32))
)PY";
  const std::string cmd = std::string(SPH_TEST_PYTHON) + " " + script + " " + path;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Snapshot s = read_snapshot(path);
  ASSERT_EQ(s.particles.size(), 50u);
  // cgs -> SI: cm -> m, g -> kg, erg/g -> J/kg, g/cm^3 -> kg/m^3.
  EXPECT_DOUBLE_EQ(s.particles.vec(Field::position).z[2], 6.0);
  EXPECT_DOUBLE_EQ(s.particles.vec(Field::velocity).x[0], 1e3);
  EXPECT_DOUBLE_EQ(s.particles.real(Field::mass)[0], 1e20);
  EXPECT_DOUBLE_EQ(s.particles.real(Field::smoothing_length)[0], 5e5);
  EXPECT_DOUBLE_EQ(s.particles.real(Field::internal_energy)[0], 1e6);
  EXPECT_DOUBLE_EQ(s.particles.real(Field::density)[0], 3000.0);
  EXPECT_EQ(s.particles.integer(Field::particle_id)[49], 50);
  EXPECT_EQ(s.particles.integer(Field::material_id)[1], 401);
  EXPECT_DOUBLE_EQ(s.header.box_size[1], 1e8);
}

// ---- bad input: each case its own message -----------------------------------------------

std::string read_error(const std::string& path) {
  try {
    ReadOptions options;
    options.check = eos::check_material_ids;  // as sphrun and icgen read initial conditions
    read_snapshot(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Write snapshot `s`, then edit it with `edit` (an h5py snippet acting on file `f`); the
// file's path, or "" if the script failed.
std::string edited(const test::TempDir& dir, const Snapshot& s, const std::string& edit) {
  const std::string path = dir.file("bad.h5");
  write_snapshot(path, s);
  const std::string script = dir.file("edit.py");
  std::ofstream(script) << "import sys, h5py, numpy as np\nf = h5py.File(sys.argv[1], 'r+')\n"
                        << edit << "\nf.close()\n";
  const std::string cmd = std::string(SPH_TEST_PYTHON) + " " + script + " " + path;
  return std::system(cmd.c_str()) == 0 ? path : "";
}

// Write a snapshot (by default sample_snapshot(20)), then damage it with `edit`: the error.
std::string damaged(const test::TempDir& dir, const std::string& edit, const Snapshot& s) {
  const std::string path = edited(dir, s, edit);
  return path.empty() ? "script failed" : read_error(path);
}
std::string damaged(const test::TempDir& dir, const std::string& edit) {
  return damaged(dir, edit, sample_snapshot(20));
}

TEST(SnapshotBadInput, MissingFile) {
  EXPECT_EQ(read_error("/nonexistent/x.h5"), "/nonexistent/x.h5: no such file");
}

TEST(SnapshotBadInput, NotHdf5) {
  test::TempDir dir;
  std::ofstream(dir.file("text.h5")) << "this is not hdf5\n";
  EXPECT_EQ(read_error(dir.file("text.h5")), dir.file("text.h5") + ": is not an HDF5 file");
  std::ofstream(dir.file("empty.h5")).close();
  EXPECT_EQ(read_error(dir.file("empty.h5")),
            dir.file("empty.h5") + ": is empty, not an HDF5 file");
  EXPECT_THROW(snapshot_from_bytes("garbage", "-"), InputError);
}

TEST(SnapshotBadInput, TruncatedFile) {
  test::TempDir dir;
  const std::string bytes = snapshot_to_bytes(sample_snapshot(2000));
  std::ofstream(dir.file("cut.h5"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(read_error(dir.file("cut.h5")), "no error");
}

TEST(SnapshotBadInput, MissingRequiredDataset) {
  test::TempDir dir;
  EXPECT_NE(damaged(dir, "del f['PartType0/Masses']")
                .find("required dataset /PartType0/Masses is missing"),
            std::string::npos);
  EXPECT_NE(damaged(dir, "del f['PartType0/SmoothingLengths']\ndel f['PartType0/SmoothingLength']")
                .find("/PartType0/SmoothingLengths (or SmoothingLength) is missing"),
            std::string::npos);
  EXPECT_NE(damaged(dir, "del f['PartType0']").find("no particle group /PartType0"),
            std::string::npos);
}

TEST(SnapshotBadInput, WrongShapeOrLength) {
  test::TempDir dir;
  EXPECT_NE(damaged(dir,
                    "del f['PartType0/Coordinates']\n"
                    "f['PartType0/Coordinates'] = np.zeros((20, 2))")
                .find("/PartType0/Coordinates has shape (20, 2), expected (N, 3)"),
            std::string::npos);
  EXPECT_NE(damaged(dir, "del f['PartType0/Masses']\nf['PartType0/Masses'] = np.ones(19)")
                .find("/PartType0/Masses has 19 entries, expected 20"),
            std::string::npos);
}

TEST(SnapshotBadInput, NonFiniteValues) {
  test::TempDir dir;
  EXPECT_NE(damaged(dir, "f['PartType0/InternalEnergies'][3] = np.nan")
                .find("/PartType0/InternalEnergies entry 3 is not finite (nan)"),
            std::string::npos);
  EXPECT_NE(damaged(dir, "f['PartType0/Coordinates'][5, 1] = np.inf")
                .find("/PartType0/Coordinates entry 5 is not finite (inf)"),
            std::string::npos);
}

TEST(SnapshotBadInput, NonPositiveMassOrSmoothingLength) {
  test::TempDir dir;
  EXPECT_NE(damaged(dir, "f['PartType0/Masses'][7] = 0.0")
                .find("/PartType0/Masses entry 7 is not positive (0)"),
            std::string::npos);
  EXPECT_NE(damaged(dir, "f['PartType0/SmoothingLengths'][2] = -1.5")
                .find("/PartType0/SmoothingLengths entry 2 is not positive (-1.5)"),
            std::string::npos);
}

TEST(SnapshotBadInput, DuplicateIds) {
  test::TempDir dir;
  EXPECT_NE(
      damaged(dir, "f['PartType0/ParticleIDs'][9] = 4").find("duplicate ID 4 at entries 3 and 9"),
      std::string::npos);
}

TEST(SnapshotBadInput, UnknownMaterialId) {
  test::TempDir dir;
  EXPECT_NE(damaged(dir, "f['PartType0/MaterialIDs'][11] = 555")
                .find("/PartType0/MaterialIDs entry 11: unknown material ID 555"),
            std::string::npos);
}

// u < 0 is refused for an ideal gas or a table (their P and ln u need u >= 0), kept for
// Tillotson (100s) and custom (900s) IDs, whose floor the run checks once densities are known.
TEST(SnapshotBadInput, NegativeInternalEnergyOnlyForTillotson) {
  test::TempDir dir;
  EXPECT_NE(damaged(dir,
                    "f['PartType0/MaterialIDs'][3] = 0\n"
                    "f['PartType0/InternalEnergies'][3] = -2.5")
                .find("/PartType0/InternalEnergies entry 3 is negative (-2.5) for ideal_gas "
                      "(material 0): only Tillotson materials take u < 0"),
            std::string::npos);
  EXPECT_NE(damaged(dir,
                    "f['PartType0/MaterialIDs'][4] = 301\n"
                    "f['PartType0/InternalEnergies'][4] = -1")
                .find("entry 4 is negative (-1) for sesame_basalt (material 301)"),
            std::string::npos);
  EXPECT_EQ(damaged(dir,
                    "f['PartType0/MaterialIDs'][:] = 103\n"
                    "f['PartType0/InternalEnergies'][5] = -4.9e4"),
            "no error");
}

// IDs stored as floats (some writers do): whole numbers are read, a fraction is refused
// rather than truncated by HDF5's conversion.
TEST(SnapshotBadInput, FloatIdsMustBeWholeNumbers) {
  test::TempDir dir;
  const std::string to_float =
      "m = f['PartType0/MaterialIDs'][:].astype(np.float64)\n"
      "del f['PartType0/MaterialIDs']\n";
  EXPECT_EQ(damaged(dir, to_float + "f['PartType0/MaterialIDs'] = m"), "no error");
  EXPECT_NE(damaged(dir, to_float + "m[7] = 101.5\nf['PartType0/MaterialIDs'] = m")
                .find("/PartType0/MaterialIDs entry 7 is 101.5, not a whole number"),
            std::string::npos);
}

TEST(SnapshotBadInput, UnwritableFolderLeavesNothing) {
  try {
    write_snapshot("/nonexistent-folder/out.h5", sample_snapshot(5));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("output folder '/nonexistent-folder' does not exist"),
              std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-folder/out.h5"));
}

TEST(SnapshotBadInput, FailedWriteKeepsExistingOutput) {
  test::TempDir dir;
  const std::string path = dir.file("result.h5");
  write_snapshot(path, sample_snapshot(5));
  const std::string before = snapshot_to_bytes(read_snapshot(path));
  Snapshot broken = sample_snapshot(5);
  broken.parameters.push_back({"", "empty attribute names are rejected by HDF5"});
  EXPECT_ANY_THROW(write_snapshot(path, broken));
  remove_pending_temporaries();
  EXPECT_EQ(snapshot_to_bytes(read_snapshot(path)), before);
  EXPECT_EQ(dir.entries(), 1u);
}

// A number type HDF5 would convert bit by bit (an integer using 20 of its 32 bits, as a
// damaged type message reads) is refused before any read: HDF5 1.10's bitwise conversion
// overran its stack on a fuzzed file (tests/unit/fuzz_readers.cpp).
TEST(SnapshotBadInput, UnusualNumberTypesAreRefused) {
  test::TempDir dir;
  write_snapshot(dir.file("snap.h5"), sample_snapshot(50));
  {
    hid_t f = H5Fopen(dir.file("snap.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/PartType0/Masses", H5P_DEFAULT), 0);
    hid_t type = H5Tcopy(H5T_STD_I32LE);
    H5Tset_precision(type, 20);
    const hsize_t n = 50;
    hid_t space = H5Screate_simple(1, &n, nullptr);
    hid_t d =
        H5Dcreate2(f, "/PartType0/Masses", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::vector<int> ones(n, 1);
    ASSERT_GE(H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, ones.data()), 0);
    H5Dclose(d);
    H5Sclose(space);
    H5Tclose(type);
    H5Fclose(f);
  }
  try {
    read_snapshot(dir.file("snap.h5"));
    FAIL() << "an integer of 20 bits was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("Masses"), std::string::npos) << what;
    EXPECT_NE(what.find("unusual number type"), std::string::npos) << what;
  }
}

// ---- pools: the flaw thresholds (FieldKind::pool) ---------------------------------------

constexpr Field pool_field = Field::activation_thresholds;

/// sample_snapshot with flaws: particle i has i % 4 of them, ascending; the pool is filled in
/// reverse particle order (first indices out of particle order, as after a Morton sort).
Snapshot flawed_snapshot(std::size_t n = 20) {
  Snapshot s = sample_snapshot(n);
  Particles& p = s.particles;
  p.require(pool_field);
  const auto first = p.integer(Field::first_flaw_index);
  const auto count = p.integer(Field::flaw_count);
  std::vector<double> pool;
  for (std::size_t i = n; i-- > 0;) {
    first[i] = static_cast<std::int64_t>(pool.size());
    count[i] = static_cast<std::int64_t>(i % 4);
    for (std::int64_t k = 0; k < count[i]; ++k)
      pool.push_back(1e-4 * static_cast<double>(i + 1) + 1e-6 * static_cast<double>(k));
  }
  p.assign_pool(pool_field, std::move(pool));
  return s;
}

// A file written in pieces (the MPI-IO writer's calls under 2 GB, here of 1 kB: several per
// vector dataset) is the file written in one call, byte for byte; and the in-memory image is
// the file. tests/mpi/snapshot_files.cpp divides the rows over ranks too.
TEST(SnapshotIO, PiecesAndImagesGiveTheFilesBytes) {
  test::TempDir dir;
  const Snapshot s = flawed_snapshot(500);
  write_snapshot(dir.file("whole.h5"), s);
  FilePart part = whole_file(s.particles);
  part.piece_bytes = 1000;
  write_snapshot_part(dir.file("pieces.h5"), "pieces.h5", s, part);
  const std::string whole = read_file(dir.file("whole.h5"));
  EXPECT_EQ(whole, read_file(dir.file("pieces.h5")));
  EXPECT_EQ(whole, snapshot_to_bytes(s));
  expect_identical(s, read_snapshot(dir.file("pieces.h5")));
}

std::vector<double> thresholds_of(const Particles& p, std::size_t i) {
  const auto pool = p.pool(pool_field);
  const auto first = static_cast<std::size_t>(p.integer(Field::first_flaw_index)[i]);
  const auto count = static_cast<std::size_t>(p.integer(Field::flaw_count)[i]);
  if (first + count > pool.size()) return {-1.0};
  return {pool.begin() + static_cast<std::ptrdiff_t>(first),
          pool.begin() + static_cast<std::ptrdiff_t>(first + count)};
}

void expect_same_thresholds(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(thresholds_of(a, i), thresholds_of(b, i)) << "particle " << i;
}

TEST(SnapshotPool, RoundTripIsBitIdentical) {
  test::TempDir dir;
  const Snapshot s = flawed_snapshot(257);
  write_snapshot(dir.file("snap.h5"), s);
  expect_identical(s, read_snapshot(dir.file("snap.h5")));
  expect_identical(s, snapshot_from_bytes(snapshot_to_bytes(s), "image"));
  // A 1D dataset of the pool's own length, with the unit metadata of every dataset.
  hid_t f = H5Fopen(dir.file("snap.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, "/PartType0/ActivationThresholds", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  hid_t space = H5Dget_space(d);
  hsize_t dims[2] = {};
  EXPECT_EQ(H5Sget_simple_extent_ndims(space), 1);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  EXPECT_EQ(dims[0], s.particles.pool(pool_field).size());
  for (const char* attr : {"Description", "U_M exponent", "Expression for physical CGS units",
                           "Conversion factor to CGS (not including cosmological corrections)"})
    EXPECT_GT(H5Aexists(d, attr), 0) << attr;
  H5Sclose(space);
  H5Dclose(d);
  for (const char* name : {"/PartType0/NumFlaws", "/PartType0/FirstFlawIndices"})
    EXPECT_GT(H5Lexists(f, name, H5P_DEFAULT), 0) << name;
  H5Fclose(f);
}

TEST(SnapshotPool, EmptyPoolRoundTrips) {
  Snapshot s = sample_snapshot(8);
  s.particles.require(pool_field);  // every particle without flaws
  const Snapshot back = snapshot_from_bytes(snapshot_to_bytes(s), "image");
  ASSERT_TRUE(back.particles.has(pool_field));
  EXPECT_TRUE(back.particles.pool(pool_field).empty());
  expect_identical(s, back);
}

TEST(SnapshotPool, WrittenFieldsAndEstimateCountThePool) {
  const Snapshot s = flawed_snapshot(100);
  const std::size_t pool_bytes = 8 * s.particles.pool(pool_field).size();
  Particles without = s.particles;
  without.release(pool_field);
  without.release(Field::first_flaw_index);
  without.release(Field::flaw_count);
  EXPECT_GE(estimated_file_bytes(s.particles), estimated_file_bytes(without) + pool_bytes);
  const Particles w = written_fields(s.particles);
  EXPECT_TRUE(w.has(pool_field));
  EXPECT_EQ(w.pool(pool_field).size(), s.particles.pool(pool_field).size());
  // A pool goes with its index fields: excluding one leaves out all three (the reader
  // refuses NumFlaws without ActivationThresholds and the reverse).
  const Particles cut = written_fields(s.particles, {Field::first_flaw_index});
  for (Field f : {pool_field, Field::first_flaw_index, Field::flaw_count}) EXPECT_FALSE(cut.has(f));
  const Snapshot back =
      snapshot_from_bytes(snapshot_to_bytes(s, {}, {Field::first_flaw_index}), "image");
  for (Field f : {pool_field, Field::first_flaw_index, Field::flaw_count})
    EXPECT_FALSE(back.particles.has(f));
}

// SWIFT's own files carry FirstFlawIndices; a file without them is a ragged array in particle
// order, the first indices the prefix sums of NumFlaws.
const char* const to_ragged =
    "g = f['PartType0']\n"
    "c = g['NumFlaws'][:]\n"
    "s = g['FirstFlawIndices'][:]\n"
    "a = g['ActivationThresholds'][:]\n"
    "ragged = np.concatenate([a[s[i]:s[i] + c[i]] for i in range(len(c))])\n"
    "del g['FirstFlawIndices']\n"
    "del g['ActivationThresholds']\n";

TEST(SnapshotPool, FirstIndicesFromTheCountsWhenAbsent) {
  test::TempDir dir;
  const Snapshot s = flawed_snapshot(20);
  const std::string path =
      edited(dir, s, std::string(to_ragged) + "g['ActivationThresholds'] = ragged");
  ASSERT_FALSE(path.empty());
  const Snapshot back = read_snapshot(path);
  const auto first = back.particles.integer(Field::first_flaw_index);
  const auto count = back.particles.integer(Field::flaw_count);
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < back.particles.size(); ++i) {
    EXPECT_EQ(first[i], sum) << i;
    sum += count[i];
  }
  EXPECT_EQ(static_cast<std::size_t>(sum), back.particles.pool(pool_field).size());
  expect_same_thresholds(s.particles, back.particles);
  EXPECT_EQ(
      damaged(dir, std::string(to_ragged) + "g['ActivationThresholds'] = np.append(ragged, 1.0)",
              s),
      path +
          ": without /PartType0/FirstFlawIndices, the entries of /PartType0/NumFlaws "
          "must add up to the 31 entries of /PartType0/ActivationThresholds; they add up "
          "to 30");
}

// Some SWIFT example scripts write ActivationThresholds as (N, K): row i holds particle i's
// NumFlaws[i] <= K thresholds (here padded with NaN, which no particle refers to).
const char* const to_rows =
    "g = f['PartType0']\n"
    "c = g['NumFlaws'][:]\n"
    "s = g['FirstFlawIndices'][:]\n"
    "a = g['ActivationThresholds'][:]\n"
    "K = int(c.max())\n"
    "m = np.full((len(c), K), np.nan)\n"
    "for i in range(len(c)): m[i, :c[i]] = a[s[i]:s[i] + c[i]]\n"
    "del g['FirstFlawIndices']\n"
    "del g['ActivationThresholds']\n"
    "g['ActivationThresholds'] = m\n";

TEST(SnapshotPool, ReadsTheTwoDimensionalLayout) {
  test::TempDir dir;
  const Snapshot s = flawed_snapshot(20);
  const std::string path = edited(dir, s, to_rows);
  ASSERT_FALSE(path.empty());
  const Snapshot back = read_snapshot(path);
  EXPECT_EQ(back.particles.pool(pool_field).size(), 20u * 3u);
  for (std::size_t i = 0; i < 20; ++i)
    EXPECT_EQ(back.particles.integer(Field::first_flaw_index)[i], static_cast<std::int64_t>(3 * i));
  expect_same_thresholds(s.particles, back.particles);
  // Written back, it is the 1D layout with FirstFlawIndices, and reads the same.
  expect_identical(back, snapshot_from_bytes(snapshot_to_bytes(back), "image"));
  EXPECT_EQ(damaged(dir, std::string(to_rows) + "g['NumFlaws'][5] = 4", s),
            path +
                ": /PartType0/NumFlaws entry 5 (ID 6) is 4, more than the 3 columns of "
                "/PartType0/ActivationThresholds");
  EXPECT_NE(damaged(dir,
                    std::string(to_rows) + "del g['ActivationThresholds']\n"
                                           "g['ActivationThresholds'] = np.zeros((19, 3))",
                    s)
                .find("/PartType0/ActivationThresholds has shape (19, 3), expected (M,) or (N, K) "
                      "with N = 20 particles"),
            std::string::npos);
}

TEST(SnapshotPool, BadIndicesAreRefused) {
  test::TempDir dir;
  const Snapshot s = flawed_snapshot(20);
  const std::string path = dir.file("bad.h5");
  const std::size_t length = s.particles.pool(pool_field).size();
  EXPECT_EQ(damaged(dir, "f['PartType0/FirstFlawIndices'][3] = " + std::to_string(length - 1), s),
            path + ": /PartType0/FirstFlawIndices entry 3 (ID 4) is " + std::to_string(length - 1) +
                " with 3 flaws (/PartType0/NumFlaws): beyond the " + std::to_string(length) +
                " entries of /PartType0/ActivationThresholds");
  EXPECT_EQ(damaged(dir, "f['PartType0/FirstFlawIndices'][3] = -2", s),
            path + ": /PartType0/FirstFlawIndices entry 3 (ID 4) is negative (-2)");
  EXPECT_EQ(damaged(dir, "f['PartType0/NumFlaws'][2] = -1", s),
            path + ": /PartType0/NumFlaws entry 2 (ID 3) is negative (-1)");
}

TEST(SnapshotPool, BadThresholdsAreRefused) {
  test::TempDir dir;
  const Snapshot s = flawed_snapshot(20);
  const std::string path = dir.file("bad.h5");
  const auto j = static_cast<std::size_t>(s.particles.integer(Field::first_flaw_index)[3]);
  auto entry = [&](std::size_t k) {
    return "/PartType0/ActivationThresholds entry " + std::to_string(j + k) + " (flaw " +
           std::to_string(k) + " of particle 3, ID 4) ";
  };
  auto at = [&](std::size_t k) {
    return "f['PartType0/ActivationThresholds'][" + std::to_string(j + k) + "] = ";
  };
  EXPECT_EQ(damaged(dir, at(1) + "np.nan", s), path + ": " + entry(1) + "is not finite (nan)");
  EXPECT_EQ(damaged(dir, at(0) + "-0.25", s), path + ": " + entry(0) + "is negative (-0.25)");
  const std::string descending = damaged(dir, at(2) + "0.0", s);
  EXPECT_EQ(
      descending.rfind(path + ": " + entry(2) + "is 0, below the particle's previous flaw (", 0),
      0u)
      << descending;
  EXPECT_NE(descending.find("): each particle's thresholds must ascend"), std::string::npos)
      << descending;
  // Entries no particle refers to are not judged: particle 0 has no flaws; a NaN after the
  // last referenced entry of the (N, K) layout is covered above. Without validation the
  // values pass.
  const std::string nan_path = edited(dir, s, at(1) + "np.nan");
  ReadOptions unchecked;
  unchecked.validate = false;
  EXPECT_TRUE(std::isnan(read_snapshot(nan_path, unchecked).particles.pool(pool_field)[j + 1]));
}

TEST(SnapshotPool, MissingPoolOrCountsAreRefused) {
  test::TempDir dir;
  const Snapshot s = flawed_snapshot(20);
  const std::string path = dir.file("bad.h5");
  EXPECT_EQ(damaged(dir, "del f['PartType0/ActivationThresholds']", s),
            path +
                ": /PartType0/NumFlaws and /PartType0/FirstFlawIndices need "
                "/PartType0/ActivationThresholds, which is missing");
  EXPECT_EQ(
      damaged(dir, "del f['PartType0/ActivationThresholds']\ndel f['PartType0/FirstFlawIndices']",
              s),
      path + ": /PartType0/NumFlaws needs /PartType0/ActivationThresholds, which is missing");
  EXPECT_EQ(damaged(dir, "del f['PartType0/NumFlaws']", s),
            path + ": /PartType0/ActivationThresholds needs /PartType0/NumFlaws, which is missing");
  // The structure is checked with or without value validation.
  const std::string no_pool = edited(dir, s, "del f['PartType0/ActivationThresholds']");
  ReadOptions unchecked;
  unchecked.validate = false;
  EXPECT_THROW(read_snapshot(no_pool, unchecked), InputError);
}

}  // namespace
}  // namespace sph::io
