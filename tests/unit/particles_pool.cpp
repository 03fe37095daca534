// Pool fields (FieldKind::pool: the flaw thresholds, one flat array into which the particles'
// first_flaw_index and flaw_count point): reordering, resizing and selecting particles move
// only the index fields and leave the pool's bytes as they were; appending concatenates pools
// and offsets the appended first indices; VTK export skips pools; images refuse them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sph/analysis/vtk_export.hpp"
#include "sph/analysis/vtk_read.hpp"
#include "sph/core/error.hpp"
#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/render/sph_image.hpp"
#include "support/bitwise.hpp"
#include "support/particles_fixture.hpp"
#include "support/temp_dir.hpp"

namespace sph {
namespace {

constexpr Field pool_field = Field::activation_thresholds;

/// Particle i gets i % 4 flaws, ascending and distinct between particles; the pool is filled
/// in reverse particle order, so that the first indices do not follow the particles.
void add_flaws(Particles& p, double scale = 1.0) {
  p.require(pool_field);
  const auto first = p.integer(Field::first_flaw_index);
  const auto count = p.integer(Field::flaw_count);
  std::vector<double> pool;
  for (std::size_t i = p.size(); i-- > 0;) {
    first[i] = static_cast<std::int64_t>(pool.size());
    count[i] = static_cast<std::int64_t>(i % 4);
    for (std::int64_t k = 0; k < count[i]; ++k)
      pool.push_back(scale * (1e-4 * static_cast<double>(i + 1) + 1e-6 * static_cast<double>(k)));
  }
  p.assign_pool(pool_field, std::move(pool));
}

/// Particle i's thresholds, looked up through its index fields.
std::vector<double> thresholds_of(const Particles& p, std::size_t i) {
  const auto pool = p.pool(pool_field);
  const auto first = static_cast<std::size_t>(p.integer(Field::first_flaw_index)[i]);
  const auto count = static_cast<std::size_t>(p.integer(Field::flaw_count)[i]);
  EXPECT_LE(first + count, pool.size());
  return {pool.begin() + static_cast<std::ptrdiff_t>(first),
          pool.begin() + static_cast<std::ptrdiff_t>(first + count)};
}

/// Every particle's thresholds by particle ID.
std::map<std::int64_t, std::vector<double>> thresholds_by_id(const Particles& p) {
  std::map<std::int64_t, std::vector<double>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    out[p.integer(Field::particle_id)[i]] = thresholds_of(p, i);
  return out;
}

std::vector<double> pool_copy(const Particles& p) {
  const auto v = p.pool(pool_field);
  return {v.begin(), v.end()};
}

bool same_bytes(const std::vector<double>& a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), b.size_bytes()) == 0;
}

TEST(ParticlesPool, RequireAllocatesAnEmptyPoolWithItsIndexFields) {
  Particles p(6);
  p.require(pool_field);
  EXPECT_TRUE(p.has(pool_field));
  EXPECT_TRUE(p.has(Field::first_flaw_index));
  EXPECT_TRUE(p.has(Field::flaw_count));
  EXPECT_TRUE(p.pool(pool_field).empty());
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(p.integer(Field::first_flaw_index)[i], 0);
    EXPECT_EQ(p.integer(Field::flaw_count)[i], 0);
  }
  // Pools are not per-particle storage; their bytes are counted apart.
  EXPECT_EQ(p.bytes_per_particle(), 2 * sizeof(std::int64_t));
  p.assign_pool(pool_field, {0.1, 0.2, 0.3});
  EXPECT_EQ(p.pool(pool_field).size(), 3u);
  EXPECT_EQ(p.pool_bytes(), 3 * sizeof(double));
  EXPECT_EQ(p.bytes_per_particle(), 2 * sizeof(std::int64_t));
  EXPECT_EQ(std::as_const(p).pool(pool_field)[2], 0.3);
}

TEST(ParticlesPool, AccessAsTheWrongKindThrows) {
  Particles p(4);
  EXPECT_THROW(p.pool(pool_field), std::logic_error);  // absent
  p.require(Field::mass);
  p.require(pool_field);
  EXPECT_THROW(p.pool(Field::mass), std::logic_error);                // not a pool
  EXPECT_THROW(p.pool(Field::flaw_count), std::logic_error);          // an index, not the pool
  EXPECT_THROW(p.real(pool_field), std::logic_error);                 // a pool, not real
  EXPECT_THROW(p.integer(pool_field), std::logic_error);              // nor integer
  EXPECT_THROW(p.component(pool_field, 0), std::logic_error);         // nor components
  EXPECT_THROW(p.assign_pool(Field::mass, {1.0}), std::logic_error);  // not a pool
  EXPECT_FALSE(p.has(Field::density));
  p.release(pool_field);
  EXPECT_FALSE(p.has(pool_field));
  EXPECT_THROW(std::as_const(p).pool(pool_field), std::logic_error);
}

TEST(ParticlesPool, PermuteMovesTheIndicesAndKeepsThePool) {
  Particles p = test::random_particles(200);
  add_flaws(p);
  const auto before = thresholds_by_id(p);
  const std::vector<double> pool = pool_copy(p);
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937_64(7));
  const Particles unpermuted = p;
  p.permute(order);
  EXPECT_TRUE(same_bytes(pool, p.pool(pool_field)));  // the pool did not move
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.integer(Field::flaw_count)[i], unpermuted.integer(Field::flaw_count)[order[i]]);
    EXPECT_EQ(p.integer(Field::first_flaw_index)[i],
              unpermuted.integer(Field::first_flaw_index)[order[i]]);
  }
  EXPECT_EQ(thresholds_by_id(p), before);
  // The step's own reordering: the Morton sort.
  sort_by_morton(p);
  EXPECT_TRUE(same_bytes(pool, p.pool(pool_field)));
  EXPECT_EQ(thresholds_by_id(p), before);
}

TEST(ParticlesPool, ResizeLeavesThePool) {
  Particles p = test::random_particles(10);
  add_flaws(p);
  const auto pool = pool_copy(p);
  const auto before = thresholds_by_id(p);
  p.resize(14);
  EXPECT_TRUE(same_bytes(pool, p.pool(pool_field)));
  for (std::size_t i = 10; i < 14; ++i) {
    EXPECT_EQ(p.integer(Field::flaw_count)[i], 0);
    EXPECT_EQ(p.integer(Field::first_flaw_index)[i], 0);
  }
  p.resize(10);
  EXPECT_TRUE(same_bytes(pool, p.pool(pool_field)));
  EXPECT_EQ(thresholds_by_id(p), before);
  p.resize(3);
  EXPECT_TRUE(same_bytes(pool, p.pool(pool_field)));  // entries of dropped particles remain
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(thresholds_of(p, i), before.at(static_cast<std::int64_t>(i + 1)));
}

TEST(ParticlesPool, SelectKeepsThePoolWhole) {
  Particles p = test::random_particles(40);
  add_flaws(p);
  const auto pool = pool_copy(p);
  const auto before = thresholds_by_id(p);
  std::vector<std::uint8_t> keep(p.size(), 0);
  for (std::size_t i = 0; i < keep.size(); i += 3) keep[i] = 1;
  p.select(keep);
  ASSERT_EQ(p.size(), 14u);
  EXPECT_TRUE(same_bytes(pool, p.pool(pool_field)));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::int64_t id = p.integer(Field::particle_id)[i];
    EXPECT_EQ(id, static_cast<std::int64_t>(3 * i + 1));
    EXPECT_EQ(thresholds_of(p, i), before.at(id));
  }
}

TEST(ParticlesPool, CompactWritesThePoolInParticleOrder) {
  Particles p = test::random_particles(40);
  add_flaws(p);  // the pool in reverse particle order
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = (7 * i) % order.size();
  p.permute(order);
  std::vector<std::uint8_t> keep(p.size(), 0);
  for (std::size_t i = 0; i < keep.size(); i += 3) keep[i] = 1;
  p.select(keep);
  const auto before = thresholds_by_id(p);
  p.compact_pools();
  // Particle i's entries follow particle i - 1's, the dropped ones' are gone, each particle
  // keeps its own thresholds.
  std::vector<double> expected;
  std::int64_t next = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.integer(Field::first_flaw_index)[i], next) << i;
    next += p.integer(Field::flaw_count)[i];
    const auto mine = before.at(p.integer(Field::particle_id)[i]);
    expected.insert(expected.end(), mine.begin(), mine.end());
    EXPECT_EQ(thresholds_of(p, i), mine) << i;
  }
  EXPECT_TRUE(same_bytes(expected, p.pool(pool_field)));
  // Compacting again changes nothing.
  const auto pool = pool_copy(p);
  p.compact_pools();
  EXPECT_TRUE(same_bytes(pool, p.pool(pool_field)));
}

TEST(ParticlesPool, AppendConcatenatesPoolsAndOffsetsTheFirstIndices) {
  Particles a = test::random_particles(9, 1);
  Particles b = test::random_particles(13, 2);
  add_flaws(a, 1.0);
  add_flaws(b, 2.0);
  const auto pool_a = pool_copy(a), pool_b = pool_copy(b);
  std::vector<std::vector<double>> expected;
  for (std::size_t i = 0; i < a.size(); ++i) expected.push_back(thresholds_of(a, i));
  for (std::size_t i = 0; i < b.size(); ++i) expected.push_back(thresholds_of(b, i));
  a.append(b);
  ASSERT_EQ(a.size(), 22u);
  std::vector<double> concatenated = pool_a;
  concatenated.insert(concatenated.end(), pool_b.begin(), pool_b.end());
  EXPECT_TRUE(same_bytes(concatenated, a.pool(pool_field)));
  for (std::size_t i = 0; i < b.size(); ++i)
    EXPECT_EQ(a.integer(Field::first_flaw_index)[9 + i],
              b.integer(Field::first_flaw_index)[i] + static_cast<std::int64_t>(pool_a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(thresholds_of(a, i), expected[i]) << i;
}

TEST(ParticlesPool, AppendWithThePoolOnOneSideOnly) {
  // This side has the pool, the other not (its stray flaw counts index nothing here).
  Particles a = test::random_particles(5, 1);
  add_flaws(a);
  const auto pool_a = pool_copy(a);
  Particles b = test::random_particles(4, 2);
  b.require(Field::flaw_count);
  for (auto& c : b.integer(Field::flaw_count)) c = 3;
  a.append(b);
  ASSERT_EQ(a.size(), 9u);
  EXPECT_TRUE(same_bytes(pool_a, a.pool(pool_field)));
  for (std::size_t i = 5; i < 9; ++i) {
    EXPECT_EQ(a.integer(Field::flaw_count)[i], 0);
    EXPECT_EQ(a.integer(Field::first_flaw_index)[i], 0);
  }
  // The other side has it: this side's particles get no entries, the pool is the other's.
  Particles c = test::random_particles(3, 3);
  Particles d = test::random_particles(6, 4);
  add_flaws(d);
  const auto pool_d = pool_copy(d);
  c.append(d);
  ASSERT_TRUE(c.has(pool_field));
  EXPECT_TRUE(same_bytes(pool_d, c.pool(pool_field)));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.integer(Field::flaw_count)[i], 0);
    EXPECT_EQ(c.integer(Field::first_flaw_index)[i], 0);
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    EXPECT_EQ(thresholds_of(c, 3 + i), thresholds_of(d, i));
  // Appending to itself doubles the particles and the pool.
  Particles e = test::random_particles(4, 5);
  add_flaws(e);
  const auto pool_e = pool_copy(e);
  e.append(e);
  ASSERT_EQ(e.size(), 8u);
  EXPECT_EQ(e.pool(pool_field).size(), 2 * pool_e.size());
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(thresholds_of(e, 4 + i), thresholds_of(e, i));
}

TEST(ParticlesPool, CopiesCompareBitForBit) {
  Particles p = test::random_particles(12);
  add_flaws(p);
  const Particles q = p;
  test::expect_same_bits(p, q, "copy");
  EXPECT_TRUE(same_bytes(pool_copy(p), q.pool(pool_field)));
}

TEST(ParticlesPool, VtkSkipsThePoolAndKeepsItsIndexFields) {
  test::TempDir dir;
  io::Snapshot s;
  s.particles = test::random_particles(30);
  add_flaws(s.particles);
  analysis::write_vtu(s, dir.file("flaws.vtu"));
  const analysis::VtkPoints v = analysis::read_vtu(dir.file("flaws.vtu"));
  EXPECT_FALSE(v.point_data.count("ActivationThresholds"));
  ASSERT_TRUE(v.point_data.count("NumFlaws"));
  ASSERT_TRUE(v.point_data.count("FirstFlawIndices"));
  EXPECT_TRUE(v.point_data.at("NumFlaws").integer);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    EXPECT_EQ(v.point_data.at("NumFlaws").values[i],
              static_cast<double>(s.particles.integer(Field::flaw_count)[i]));
}

TEST(ParticlesPool, ImagesRefuseAPoolField) {
  io::Snapshot s;
  s.particles = test::random_particles(50);
  add_flaws(s.particles);
  render::ImageOptions o;
  o.pixels_x = 16;
  o.field = "ActivationThresholds";
  try {
    render::render_map(s, o, "flaws.h5");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--field: 'ActivationThresholds' holds values per flaw, not one per particle, and "
              "cannot be shown; NumFlaws can");
  }
  o.field = "NumFlaws";  // an ordinary integer field
  EXPECT_NO_THROW(render::render_map(s, o, "flaws.h5"));
}

}  // namespace
}  // namespace sph
