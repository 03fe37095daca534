// The domain decomposition in one process (sph/parallel/): the global key tree, the split of
// its leaves by cost for P virtual ranks, and particles packed and unpacked with every field.
// The same functions on real ranks are tested in tests/mpi/decomposition.cpp.
#include "sph/parallel/domains.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "sph/core/sfc.hpp"
#include "sph/parallel/decomposition_report.hpp"
#include "sph/parallel/migration.hpp"
#include "support/particle_cloud.hpp"

namespace {
using namespace sph;
using namespace sph::parallel;

struct Keyed {
  Particles p;
  std::vector<std::uint64_t> keys;
  std::vector<std::int64_t> cost;
};

Keyed keyed_cloud(std::size_t n) {
  Keyed k{test::particle_cloud(n), {}, {}};
  const auto x = std::as_const(k.p).vec(Field::position);
  k.keys = morton_keys(x, bounding_box(x));
  sort_by_key_and_id(k.p, k.keys);
  for (std::size_t i = 0; i < n; ++i) k.cost.push_back(test::cloud_cost(k.p, i));
  return k;
}

TEST(KeyTree, LeavesAreOctreeNodesWithinTheBucket) {
  const auto k = keyed_cloud(20000);
  const KeyTree tree = build_key_tree(k.keys, 64, Communicator{});
  ASSERT_EQ(tree.leaves.size(), tree.leaf_count() + 1);
  EXPECT_EQ(tree.leaves.front(), 0u);
  EXPECT_EQ(tree.leaves.back(), key_range_end);
  EXPECT_EQ(std::accumulate(tree.counts.begin(), tree.counts.end(), std::int64_t{0}), 20000);
  for (std::size_t i = 0; i < tree.leaf_count(); ++i) {
    const std::uint64_t lo = tree.leaves[i], width = tree.leaves[i + 1] - lo;
    // An octree node: its width a power of 8 (3 bits per level) and its start aligned to it.
    EXPECT_EQ(std::countr_zero(width) % 3, 0) << "leaf " << i;
    EXPECT_EQ(std::popcount(width), 1) << "leaf " << i;
    EXPECT_EQ(lo % width, 0u) << "leaf " << i;
    EXPECT_TRUE(tree.counts[i] <= 64 || width == 1) << "leaf " << i;
    // Its parent would hold more than the bucket (else it would not have been split).
  }
  EXPECT_GT(tree.leaf_count(), 20000u / 64);
}

TEST(KeyTree, CountsOfEqualKeysStayInOneLeaf) {
  std::vector<std::uint64_t> keys(100, 12345);
  keys.push_back(99999999);
  const KeyTree tree = build_key_tree(keys, 8, Communicator{});
  const auto it = std::max_element(tree.counts.begin(), tree.counts.end());
  EXPECT_EQ(*it, 100);
  const auto leaf = static_cast<std::size_t>(it - tree.counts.begin());
  EXPECT_EQ(tree.leaves[leaf + 1] - tree.leaves[leaf], 1u);
}

// Balance for P virtual ranks: the cost per rank within the granularity of the leaves. With
// ~20000/64 leaves of cost <= 256 the ideal share is missed by at most half a leaf: at P = 16
// (share ~ 2000) that is < 7%; 1.1 is the bound at contact.
TEST(Domains, SplitByCostBalancesTheCost) {
  const auto k = keyed_cloud(20000);
  const KeyTree tree = build_key_tree(k.keys, 64, Communicator{});
  const auto leaf_cost = leaf_sums(tree, k.keys, k.cost, Communicator{});
  for (int ranks : {1, 2, 3, 4, 7, 16}) {
    const Domains d = split_by_cost(tree, leaf_cost, ranks);
    ASSERT_EQ(d.ranks(), ranks);
    EXPECT_TRUE(std::is_sorted(d.bounds.begin(), d.bounds.end()));
    const Balance b = measure_balance(d, k.keys, k.cost, Communicator{});
    EXPECT_LE(b.cost_ratio(), 1.1) << ranks << " ranks";
    EXPECT_LE(b.particle_ratio(), 1.5) << ranks << " ranks";
    EXPECT_EQ(std::accumulate(b.particles.begin(), b.particles.end(), std::int64_t{0}), 20000);
    // The cost split is not the count split: the impactor's ranks hold fewer particles.
    if (ranks >= 4) {
      EXPECT_GT(b.particle_ratio(), 1.2) << ranks << " ranks";
    }
  }
}

// A cost concentrated in a few particles would give the rest to one rank: the cap holds it.
TEST(Domains, ParticleCapLimitsARanksParticles) {
  auto k = keyed_cloud(20000);
  for (std::size_t i = 0; i < k.cost.size(); ++i) k.cost[i] = k.cost[i] == 3 ? 1000 : 1;
  const KeyTree tree = build_key_tree(k.keys, 64, Communicator{});
  const auto leaf_cost = leaf_sums(tree, k.keys, k.cost, Communicator{});
  const Balance uncapped =
      measure_balance(split_by_cost(tree, leaf_cost, 4, 1e9), k.keys, k.cost, Communicator{});
  EXPECT_GT(uncapped.particle_ratio(), 2.0);
  const Balance capped =
      measure_balance(split_by_cost(tree, leaf_cost, 4, 1.5), k.keys, k.cost, Communicator{});
  EXPECT_LE(capped.particle_ratio(), 1.5);
  const RebalancePolicy policy;
  EXPECT_TRUE(policy.needed(uncapped));
}

TEST(Domains, OwnerOfAKey) {
  const Domains d{{0, 100, 100, 5000, key_range_end}};
  EXPECT_EQ(d.owner(0), 0);
  EXPECT_EQ(d.owner(99), 0);
  EXPECT_EQ(d.owner(100), 2);  // rank 1's range is empty
  EXPECT_EQ(d.owner(key_range_end - 1), 3);
  EXPECT_EQ(single_domain().owner(12345), 0);
}

// Every field, the pool's entries with their particles, in the order given.
TEST(Migration, PackAndUnpackCarryEveryField) {
  const Particles p = test::particle_cloud(500);
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < 500; i += 3) which.push_back(499 - i);
  Particles q(0);
  for (Field f : p.fields()) q.require(f);
  unpack_append(q, pack(p, which));
  unpack_append(q, pack(p, std::vector<std::size_t>{}));
  ASSERT_EQ(q.size(), which.size());
  for (std::size_t k = 0; k < which.size(); ++k) {
    const std::size_t i = which[k];
    EXPECT_EQ(q.integer(Field::particle_id)[k], p.integer(Field::particle_id)[i]);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(q.vec(Field::position)[c][k], p.vec(Field::position)[c][i]);
      EXPECT_EQ(q.vec(Field::velocity)[c][k], p.vec(Field::velocity)[c][i]);
    }
    EXPECT_EQ(q.real(Field::mass)[k], p.real(Field::mass)[i]);
    EXPECT_EQ(q.real(Field::smoothing_length)[k], p.real(Field::smoothing_length)[i]);
    const auto n = q.integer(Field::flaw_count)[k];
    ASSERT_EQ(n, p.integer(Field::flaw_count)[i]);
    for (std::int64_t f = 0; f < n; ++f)
      EXPECT_EQ(q.pool(Field::activation_thresholds)[static_cast<std::size_t>(
                    q.integer(Field::first_flaw_index)[k] + f)],
                p.pool(Field::activation_thresholds)[static_cast<std::size_t>(
                    p.integer(Field::first_flaw_index)[i] + f)]);
  }
  // Only the entries of the packed particles travel.
  std::int64_t entries = 0;
  for (std::size_t i : which) entries += p.integer(Field::flaw_count)[i];
  EXPECT_EQ(static_cast<std::int64_t>(q.pool(Field::activation_thresholds).size()), entries);
}

TEST(Migration, UnpackRefusesOtherFieldsAndCutMessages) {
  const Particles p = test::particle_cloud(10);
  const std::vector<std::size_t> all{0, 1, 2};
  const auto bytes = pack(p, all);
  Particles other(0);
  other.require(Field::position);
  EXPECT_THROW(unpack_append(other, bytes), std::runtime_error);
  Particles same(0);
  for (Field f : p.fields()) same.require(f);
  EXPECT_THROW(unpack_append(same, std::span(bytes).first(bytes.size() - 1)), std::runtime_error);
}

TEST(Migration, SortByKeyThenId) {
  Particles p(4);
  p.require(Field::particle_id);
  auto id = p.integer(Field::particle_id);
  id[0] = 7;
  id[1] = 3;
  id[2] = 5;
  id[3] = 1;
  std::vector<std::uint64_t> keys{2, 1, 1, 2};
  sort_by_key_and_id(p, keys);
  EXPECT_EQ(keys, (std::vector<std::uint64_t>{1, 1, 2, 2}));
  const auto sorted = p.integer(Field::particle_id);
  EXPECT_EQ(std::vector<std::int64_t>(sorted.begin(), sorted.end()),
            (std::vector<std::int64_t>{3, 5, 1, 7}));
}

// The modelled cost of `analyze decomposition`: neighbours within H_i, brute force.
TEST(DecompositionReport, NeighbourCostsAreBruteForceCounts) {
  const Particles p = test::particle_cloud(2000);
  std::vector<double> H;
  for (double h : p.real(Field::smoothing_length)) H.push_back(5 * h);
  const auto counts = neighbour_costs(p, H);
  const auto x = p.vec(Field::position);
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::int64_t n = 0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double dx = x.x[i] - x.x[j], dy = x.y[i] - x.y[j], dz = x.z[i] - x.z[j];
      n += dx * dx + dy * dy + dz * dz < H[i] * H[i] ? 1 : 0;
    }
    ASSERT_EQ(counts[i], n) << "particle " << i;
  }
  // One rank: everything owned, no halo; the rows follow the rank counts asked for.
  const std::vector<int> ranks{1, 3};
  const auto report = decomposition_report(p, H, counts, ranks);
  ASSERT_EQ(report.rows.size(), 2u);
  EXPECT_EQ(report.rows[0].particles_max, 2000);
  EXPECT_EQ(report.rows[0].halo_max, 0);
  EXPECT_GT(report.rows[1].halo_max, 0);
  EXPECT_LE(report.rows[1].cost_ratio, 1.1);
  // The essential tree of one rank is the whole tree; of three, less, but more than a third.
  EXPECT_EQ(report.rows[0].let_particles_max, 2000);
  EXPECT_GT(report.rows[1].let_particles_max, 2000 / 3);
  EXPECT_LT(report.rows[1].let_particles_max, 2000);
  EXPECT_LT(report.rows[1].let_nodes_max, report.rows[0].let_nodes_max);
}

}  // namespace
