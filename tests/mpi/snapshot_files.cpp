// Snapshots written by the ranks together (run on 1-4 by ctest; issue 22): for any division
// of the particles over the ranks (an empty rank included) and any piece size, the file is
// the one a single process writes of all of them, byte for byte; the serial reader and the
// ranks reading their shares get the particles back; a refused target leaves what was there.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "sph/core/error.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/parallel/snapshot_output.hpp"
#include "support/particles_fixture.hpp"

namespace {
using namespace sph;
using namespace sph::parallel;

Communicator world() {
  return Communicator::world();
}

// Every kind of field a checkpoint holds: vectors, a symmetric tensor, 32- and 64-bit
// integers, and a pool (the flaw thresholds) with its index fields; particle i has i % 5
// flaws, so a rank's share of the pool is uneven.
io::Snapshot sample(std::size_t n) {
  io::Snapshot s;
  s.particles = test::random_particles(n, 7);
  Particles& p = s.particles;
  p.require(Field::deviatoric_stress);
  p.require(Field::activation_thresholds);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (double& v : p.component(Field::deviatoric_stress, c)) v = 1e8 * unit(rng);
  std::vector<double> pool;
  for (std::size_t i = 0; i < n; ++i) {
    p.integer(Field::first_flaw_index)[i] = static_cast<std::int64_t>(pool.size());
    p.integer(Field::flaw_count)[i] = static_cast<std::int64_t>(i % 5);
    for (std::size_t k = 0; k < i % 5; ++k)
      pool.push_back(1e-4 * (1 + unit(rng) * 0.5) + 1e-3 * static_cast<double>(k));
  }
  p.assign_pool(Field::activation_thresholds, std::move(pool));
  s.header.time = 42.5;
  s.header.box_size = {1e6, 1e6, 1e6};
  s.parameters = {{"run:t_end", "100"}, {"hydro:kernel", "wendland_c2"}};
  return s;
}

// Rank r's rows: uneven consecutive ranges; on 3 or more ranks rank 1 holds none.
std::pair<std::size_t, std::size_t> rows_of(std::size_t n, int rank, int ranks) {
  std::vector<std::size_t> weight(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
    weight[static_cast<std::size_t>(r)] = r == 1 && ranks > 2 ? 0 : 2 + r;
  std::size_t total = 0, before = 0;
  for (int r = 0; r < ranks; ++r) total += weight[static_cast<std::size_t>(r)];
  for (int r = 0; r < rank; ++r) before += weight[static_cast<std::size_t>(r)];
  const std::size_t mine = weight[static_cast<std::size_t>(rank)];
  return {n * before / total, n * (before + mine) / total};
}

io::Snapshot share_of(const io::Snapshot& all, std::size_t begin, std::size_t end) {
  io::Snapshot s = all;
  std::vector<std::uint8_t> keep(all.particles.size(), 0);
  for (std::size_t i = begin; i < end; ++i) keep[i] = 1;
  s.particles.select(keep);
  s.particles.compact_pools();
  return s;
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A folder every rank sees, made by rank 0.
class SharedDir {
 public:
  SharedDir() {
    std::string name;
    if (world().root()) {
      std::random_device rd;
      name = (std::filesystem::temp_directory_path() /
              ("sph-mpi-test-" + std::to_string(rd()) + "-" + std::to_string(rd())))
                 .string();
      std::filesystem::create_directories(name);
    }
    path_ = world().first_message(name);
  }
  ~SharedDir() {
    world().barrier();
    std::error_code ec;
    if (world().root()) std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Compared on rank 0, agreed by all (every rank then reaches the same collectives).
bool same_bytes_on_root(const std::string& a, const std::string& b) {
  bool same = true;
  if (world().root()) same = bytes_of(a) == bytes_of(b) && !bytes_of(a).empty();
  return !world().any(!same);
}

TEST(SnapshotFiles, RanksWriteTheSerialFileByteForByte) {
  SharedDir dir;
  constexpr std::size_t n = 3001;
  const io::Snapshot all = sample(n);
  if (world().root()) io::write_snapshot(dir.file("serial.h5"), all);
  const auto [begin, end] = rows_of(n, world().rank(), world().size());
  const io::Snapshot mine = share_of(all, begin, end);
  // Pieces of 1 kB: vectors and tensors in several calls per rank, and ranks making calls
  // that write nothing (collective transfers need every rank in every call).
  for (const std::uint64_t piece : {io::default_piece_bytes, std::uint64_t{1000}}) {
    const std::string path = dir.file("ranks_" + std::to_string(piece) + ".h5");
    write_snapshot(path, mine, world(), {}, {}, piece);
    EXPECT_TRUE(same_bytes_on_root(dir.file("serial.h5"), path))
        << "pieces of " << piece << " bytes on " << world().size() << " ranks";
  }
}

TEST(SnapshotFiles, TheSerialReaderAndTheRanksReadWhatTheRanksWrote) {
  SharedDir dir;
  constexpr std::size_t n = 1500;
  const io::Snapshot all = sample(n);
  const auto [begin, end] = rows_of(n, world().rank(), world().size());
  write_snapshot(dir.file("snap.h5"), share_of(all, begin, end), world());
  const io::Snapshot back = io::read_snapshot(dir.file("snap.h5"));
  EXPECT_EQ(back.particles.size(), n);
  EXPECT_EQ(back.header.time, all.header.time);
  EXPECT_EQ(back.parameters, all.parameters);
  for (Field f : {Field::position, Field::deviatoric_stress, Field::particle_id}) {
    for (int c = 0; c < component_count(info(f).kind); ++c)
      for (std::size_t i = 0; i < n; ++i)
        if (info(f).kind == FieldKind::integer) {
          ASSERT_EQ(back.particles.integer(f)[i], all.particles.integer(f)[i]);
        } else {
          ASSERT_EQ(back.particles.component(f, c)[i], all.particles.component(f, c)[i]);
        }
  }
  // Each particle's flaws, through the file's global first indices.
  for (std::size_t i = 0; i < n; ++i) {
    const auto count = all.particles.integer(Field::flaw_count)[i];
    ASSERT_EQ(back.particles.integer(Field::flaw_count)[i], count);
    for (std::int64_t k = 0; k < count; ++k)
      ASSERT_EQ(back.particles.pool(Field::activation_thresholds)[static_cast<std::size_t>(
                    back.particles.integer(Field::first_flaw_index)[i] + k)],
                all.particles.pool(Field::activation_thresholds)[static_cast<std::size_t>(
                    all.particles.integer(Field::first_flaw_index)[i] + k)]);
  }
  // In parallel: every rank its consecutive share of the rows, as a run reads its ICs.
  io::ReadOptions shares;
  shares.share_index = static_cast<std::size_t>(world().rank());
  shares.share_count = static_cast<std::size_t>(world().size());
  const io::Snapshot part = io::read_snapshot(dir.file("snap.h5"), shares);
  const std::size_t lo = n * shares.share_index / shares.share_count;
  ASSERT_EQ(part.particles.size(), n * (shares.share_index + 1) / shares.share_count - lo);
  for (std::size_t i = 0; i < part.particles.size(); ++i)
    ASSERT_EQ(part.particles.integer(Field::particle_id)[i],
              all.particles.integer(Field::particle_id)[lo + i]);
}

TEST(SnapshotFiles, ARefusedTargetLeavesWhatWasThere) {
  SharedDir dir;
  const io::Snapshot all = sample(400);
  const auto [begin, end] = rows_of(400, world().rank(), world().size());
  const io::Snapshot mine = share_of(all, begin, end);
  // A missing folder: every rank throws the same InputError, nothing is created.
  std::string said;
  try {
    write_snapshot(dir.file("missing/snap.h5"), mine, world());
  } catch (const InputError& e) {
    said = e.what();
  }
  EXPECT_NE(said.find("missing"), std::string::npos) << said;
  EXPECT_FALSE(world().any(said.empty()));
  // Over an existing file: the new one replaces it whole, and no temporary is left.
  if (world().root()) {
    std::ofstream(dir.file("old.h5")) << "an older result";
  }
  world().barrier();
  write_snapshot(dir.file("old.h5"), mine, world());
  if (world().root()) {
    EXPECT_EQ(io::read_snapshot(dir.file("old.h5")).particles.size(), 400u);
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(
             std::filesystem::path(dir.file("old.h5")).parent_path()))
      ++entries;
    EXPECT_EQ(entries, 1u);
  }
}

}  // namespace
