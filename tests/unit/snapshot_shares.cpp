// Reading a file in shares (io::ReadOptions::share_index/share_count, each MPI rank its own
// rows): the shares, in order, are the whole file's particles, every field bit for bit, for
// any share count (more shares than particles included); a pool (flaw thresholds) as
// write_snapshot writes it is read as the entries the share's particles address, no more.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <vector>

#include "sph/io/snapshot.hpp"
#include "support/particle_cloud.hpp"
#include "support/temp_dir.hpp"

namespace {
using namespace sph;

Particles concatenated(const std::string& path, std::size_t shares, std::size_t n,
                       bool validate = true) {
  Particles all(0);
  for (std::size_t k = 0; k < shares; ++k) {
    io::ReadOptions ro;
    ro.required = {Field::position};
    ro.validate = validate;
    ro.share_index = k;
    ro.share_count = shares;
    const io::Snapshot s = io::read_snapshot(path, ro);
    if (k == 0)
      for (Field f : s.particles.fields()) all.require(f);
    // Equal shares: N/P rounded either way.
    EXPECT_LE(s.particles.size(), n / shares + 1);
    EXPECT_GE(s.particles.size(), n / shares);
    all.append(s.particles);
  }
  return all;
}

void expect_same(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.fields(), b.fields());
  for (Field f : a.fields()) {
    const FieldKind kind = info(f).kind;
    if (kind == FieldKind::pool) continue;  // compared through each particle's entries below
    if (kind == FieldKind::integer) {
      if (f == Field::first_flaw_index) continue;
      for (std::size_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(a.integer(f)[i], b.integer(f)[i]) << info(f).name << " " << i;
      continue;
    }
    for (int c = 0; c < component_count(kind); ++c)
      ASSERT_EQ(0, std::memcmp(a.component(f, c).data(), b.component(f, c).data(),
                               a.size() * sizeof(double)))
          << info(f).name;
  }
  if (!a.has(Field::activation_thresholds)) return;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::int64_t k = 0; k < a.integer(Field::flaw_count)[i]; ++k)
      ASSERT_EQ(a.pool(Field::activation_thresholds)[static_cast<std::size_t>(
                    a.integer(Field::first_flaw_index)[i] + k)],
                b.pool(Field::activation_thresholds)[static_cast<std::size_t>(
                    b.integer(Field::first_flaw_index)[i] + k)])
          << "particle " << i;
}

TEST(SnapshotShares, SharesInOrderAreTheWholeFile) {
  test::TempDir dir;
  io::Snapshot s;
  s.particles = test::particle_cloud(1000);
  s.particles.release(Field::activation_thresholds);  // no pool: read row by row
  s.particles.require(Field::internal_energy);
  for (std::size_t i = 0; i < 1000; ++i)
    s.particles.real(Field::internal_energy)[i] = 1.0 + static_cast<double>(i);
  const std::string path = dir.file("cloud.h5");
  io::write_snapshot(path, s);
  io::ReadOptions whole_options;
  whole_options.required = {Field::position};
  const Particles whole = io::read_snapshot(path, whole_options).particles;
  for (std::size_t shares : {1, 2, 3, 7, 1000, 1500}) {
    SCOPED_TRACE(shares);
    expect_same(concatenated(path, shares, whole.size()), whole);
  }
}

// Each share holds only its own particles' entries: a rank's memory follows its share.
void expect_own_entries_only(const std::string& path, std::size_t shares) {
  for (std::size_t k = 0; k < shares; ++k) {
    io::ReadOptions ro;
    ro.required = {Field::position};
    ro.share_index = k;
    ro.share_count = shares;
    const Particles p = io::read_snapshot(path, ro).particles;
    std::int64_t entries = 0;
    for (const std::int64_t c : p.integer(Field::flaw_count)) entries += c;
    EXPECT_EQ(static_cast<std::int64_t>(p.pool(Field::activation_thresholds).size()), entries)
        << "share " << k << " of " << shares;
  }
}

TEST(SnapshotShares, APoolIsReadAsTheEntriesOfTheShare) {
  test::TempDir dir;
  io::Snapshot s;
  s.particles = test::particle_cloud(300);
  const std::string path = dir.file("flaws.h5");
  io::write_snapshot(path, s);
  io::ReadOptions whole_options;
  whole_options.required = {Field::position};
  const Particles whole = io::read_snapshot(path, whole_options).particles;
  ASSERT_TRUE(whole.has(Field::activation_thresholds));
  for (std::size_t shares : {2, 3, 5}) {
    SCOPED_TRACE(shares);
    expect_same(concatenated(path, shares, whole.size()), whole);
    expect_own_entries_only(path, shares);
  }
  // The pool in reverse particle order (as after a Morton sort without compaction): each
  // share's entries are still one range.
  Particles reversed = s.particles;
  {
    const auto count = reversed.integer(Field::flaw_count);
    auto first = reversed.integer(Field::first_flaw_index);
    const auto pool = std::as_const(s.particles).pool(Field::activation_thresholds);
    std::vector<double> entries;
    for (std::size_t i = reversed.size(); i-- > 0;) {
      const auto from = static_cast<std::size_t>(s.particles.integer(Field::first_flaw_index)[i]);
      first[i] = static_cast<std::int64_t>(entries.size());
      for (std::int64_t k = 0; k < count[i]; ++k)
        entries.push_back(pool[from + static_cast<std::size_t>(k)]);
    }
    reversed.assign_pool(Field::activation_thresholds, std::move(entries));
  }
  io::Snapshot r;
  r.particles = std::move(reversed);
  io::write_snapshot(dir.file("reversed.h5"), r);
  for (std::size_t shares : {2, 3}) {
    SCOPED_TRACE(shares);
    expect_same(concatenated(dir.file("reversed.h5"), shares, whole.size()), whole);
    expect_own_entries_only(dir.file("reversed.h5"), shares);
  }
  // Without FirstFlawIndices (a ragged array in particle order, as SWIFT's scripts write it)
  // the file is read whole and narrowed: the same particles and entries.
  const std::string ragged = dir.file("ragged.h5");
  io::write_snapshot(ragged, s);
  {
    const hid_t f = H5Fopen(ragged.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/PartType0/FirstFlawIndices", H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  for (std::size_t shares : {2, 3}) {
    SCOPED_TRACE(shares);
    expect_same(concatenated(ragged, shares, whole.size()), whole);
  }
}

}  // namespace
