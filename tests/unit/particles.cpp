// The particle store and Morton ordering.
#include "sph/core/particles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "sph/core/sfc.hpp"
#include "support/particles_fixture.hpp"

namespace sph {
namespace {

TEST(Particles, FieldsExistOnlyWhenRequired) {
  Particles p(10);
  EXPECT_FALSE(p.has(Field::potential));
  EXPECT_TRUE(p.fields().empty());
  EXPECT_EQ(p.bytes_per_particle(), 0u);
  p.require(Field::density);
  p.require(Field::position);
  EXPECT_TRUE(p.has(Field::density));
  EXPECT_EQ(p.real(Field::density).size(), 10u);
  EXPECT_EQ(p.bytes_per_particle(), 4 * sizeof(double));
  EXPECT_THROW(p.real(Field::potential), std::logic_error);  // absent
  EXPECT_THROW(p.real(Field::position), std::logic_error);   // wrong kind
  p.release(Field::density);
  EXPECT_FALSE(p.has(Field::density));
}

TEST(Particles, PermuteMovesEveryFieldTogether) {
  Particles p = test::random_particles(100);
  const Particles before = p;
  std::vector<std::size_t> order(100);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::reverse(order.begin(), order.end());
  p.permute(order);
  for (std::size_t i = 0; i < 100; ++i) {
    const std::size_t j = order[i];
    EXPECT_EQ(p.vec(Field::position).y[i], before.vec(Field::position).y[j]);
    EXPECT_EQ(p.vec(Field::velocity).z[i], before.vec(Field::velocity).z[j]);
    EXPECT_EQ(p.real(Field::mass)[i], before.real(Field::mass)[j]);
    EXPECT_EQ(p.integer(Field::particle_id)[i], before.integer(Field::particle_id)[j]);
    EXPECT_EQ(p.integer(Field::material_id)[i], before.integer(Field::material_id)[j]);
  }
}

TEST(Particles, AppendAndSelect) {
  Particles a = test::random_particles(5, 1);
  Particles b = test::random_particles(7, 2);
  b.require(Field::potential);
  a.append(b);
  EXPECT_EQ(a.size(), 12u);
  EXPECT_TRUE(a.has(Field::potential));
  EXPECT_EQ(a.real(Field::mass)[5], b.real(Field::mass)[0]);
  std::vector<std::uint8_t> keep(12, 0);
  keep[3] = keep[9] = 1;
  a.select(keep);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.real(Field::mass)[1], b.real(Field::mass)[4]);
}

TEST(Morton, KeysInterleaveBits) {
  EXPECT_EQ(morton_key(1, 0, 0), 4u);
  EXPECT_EQ(morton_key(0, 1, 0), 2u);
  EXPECT_EQ(morton_key(0, 0, 1), 1u);
  EXPECT_EQ(morton_key(3, 3, 3), 63u);
  EXPECT_EQ(morton_key((1u << 21) - 1, (1u << 21) - 1, (1u << 21) - 1), (1ULL << 63) - 1);
}

TEST(Morton, SortPutsKeysInOrderAndKeepsParticlesWhole) {
  Particles p = test::random_particles(5000);
  const Particles before = p;
  const auto order = sort_by_morton(p);
  const auto keys = morton_keys(std::as_const(p).vec(Field::position),
                                bounding_box(std::as_const(p).vec(Field::position)));
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  for (std::size_t i = 0; i < p.size(); i += 97)
    EXPECT_EQ(p.integer(Field::particle_id)[i], before.integer(Field::particle_id)[order[i]]);
  // Locality: consecutive particles in Morton order are on average far closer than random
  // pairs (the mean nearest-in-order distance scales as N^-1/3 of the box).
  double along = 0, random_pairs = 0;
  const auto x = std::as_const(p).vec(Field::position);
  for (std::size_t i = 1; i < p.size(); ++i) {
    const std::size_t j = (i * 7919) % p.size();
    along += std::hypot(x.x[i] - x.x[i - 1], x.y[i] - x.y[i - 1], x.z[i] - x.z[i - 1]);
    random_pairs += std::hypot(x.x[i] - x.x[j], x.y[i] - x.y[j], x.z[i] - x.z[j]);
  }
  EXPECT_LT(along, 0.2 * random_pairs);
}

}  // namespace
}  // namespace sph
