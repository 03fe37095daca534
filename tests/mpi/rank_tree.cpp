// This rank's part of the serial octree (sph/parallel/rank_tree.hpp), on 1-4 ranks: after
// the decomposition, every node a rank holds is the node tree::Octree builds over all
// particles with the same range (box, largest support, children, and the tree code's
// moments bit for bit); every node of its range and every node spanning ranks is there, and
// the other ranks' subtrees are not (pruned at their local roots); also with particles of
// identical keys (an oversized leaf) and for several leaf sizes.
#include "sph/parallel/rank_tree.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <set>

#include "sph/core/sfc.hpp"
#include "sph/gravity/moments.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/parallel/domains.hpp"
#include "sph/parallel/migration.hpp"
#include "support/mpi_decomposed.hpp"
#include "support/particle_cloud.hpp"

namespace {
using namespace sph;
using namespace sph::parallel;

Communicator world() {
  return Communicator::world();
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void check(Particles all, std::uint32_t leaf_size) {
  SCOPED_TRACE("leaf size " + std::to_string(leaf_size));
  // The serial tree over every particle in (key, ID) order.
  const BoundingBox box = bounding_box(std::as_const(all).vec(Field::position));
  std::vector<std::uint64_t> all_keys = morton_keys(std::as_const(all).vec(Field::position), box);
  Particles ref = all;
  sort_by_key_and_id(ref, all_keys);
  tree::Octree serial;
  serial.build(std::as_const(ref).vec(Field::position), all_keys,
               std::as_const(ref).real(Field::smoothing_length), 2.0, leaf_size);
  const gravity::Moments expected = gravity::node_moments(
      serial, std::as_const(ref).vec(Field::position), std::as_const(ref).real(Field::mass));
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> by_range;
  for (std::size_t k = 0; k < serial.nodes().size(); ++k)
    by_range[{serial.nodes()[k].first, serial.nodes()[k].last}] = k;

  // Rank r starts with particles r, r + P, ...; decomposition as a run makes it.
  test::Decomposed d = test::decomposed_share(all, box, 64, world());
  Particles& p = d.particles;
  const RankTree t = build_rank_tree(
      d.keys, std::as_const(p).vec(Field::position), std::as_const(p).real(Field::mass),
      std::as_const(p).real(Field::smoothing_length), 2.0, leaf_size, world());
  EXPECT_EQ(world().sum(static_cast<std::int64_t>(t.local_count())),
            static_cast<std::int64_t>(all.size()));
  EXPECT_EQ(t.own_end, t.nodes.size());

  // Every node held is the serial node of its range, with its box, support and moments bit
  // for bit and, unless pruned, its children; no serial node of this rank's range or
  // spanning ranks is missing.
  std::size_t differing = 0, pruned = 0;
  std::set<std::size_t> seen;
  for (std::size_t k = 0; k < t.nodes.size(); ++k) {
    const tree::Node& a = t.nodes[k];
    const auto it = by_range.find({a.first, a.last});
    if (it == by_range.end()) {
      if (differing++ == 0) ADD_FAILURE() << "node " << k << " has no serial twin";
      continue;
    }
    const std::size_t s = it->second;
    seen.insert(s);
    const tree::Node& b = serial.nodes()[s];
    bool same = a.lo == b.lo && a.hi == b.hi && same_bits(a.h_max, b.h_max);
    for (auto member :
         {&gravity::Moments::m, &gravity::Moments::cx, &gravity::Moments::cy, &gravity::Moments::cz,
          &gravity::Moments::qxx, &gravity::Moments::qxy, &gravity::Moments::qxz,
          &gravity::Moments::qyy, &gravity::Moments::qyz, &gravity::Moments::qzz})
      same = same && same_bits((t.moments.*member)[k], (expected.*member)[s]);
    if (a.pruned()) {
      ++pruned;
      same = same && !t.owns(k) && k < t.top_count;
    } else {
      same = same && a.nchild == b.nchild;
      for (std::uint32_t c = 0; same && c < a.nchild; ++c)
        same = t.nodes[a.child + c].first == serial.nodes()[b.child + c].first &&
               t.nodes[a.child + c].last == serial.nodes()[b.child + c].last;
    }
    if (!same && differing++ == 0)
      ADD_FAILURE() << "node " << k << ": [" << a.first << ", " << a.last << ") differs";
  }
  EXPECT_EQ(differing, 0u);
  const std::size_t lo = t.first_local(), hi = lo + t.local_count();
  std::size_t missing = 0;
  for (std::size_t s = 0; s < serial.nodes().size(); ++s) {
    const tree::Node& b = serial.nodes()[s];
    const bool mine = b.first >= lo && b.last <= hi && b.count() > 0;
    const bool spans = t.owner_of(b.first) != t.owner_of(b.last - 1);
    if ((mine || spans) && seen.count(s) == 0) ++missing;
  }
  EXPECT_EQ(missing, 0u);
  // The top is exactly the root, the nodes that span ranks and their children, and small.
  std::size_t top = 1;
  for (const tree::Node& b : serial.nodes())
    if (b.count() > 0 && t.owner_of(b.first) != t.owner_of(b.last - 1)) top += b.nchild;
  EXPECT_EQ(t.top_count, top);
  if (world().size() > 1) {
    EXPECT_GT(pruned, 0u);
    EXPECT_LT(t.top_count, serial.nodes().size() / 4);
  } else {
    EXPECT_EQ(t.nodes.size(), serial.nodes().size());
  }
}

TEST(RankTree, EqualsTheSerialTree) {
  const Particles cloud = test::particle_cloud(20000, 5);
  for (std::uint32_t leaf : {16u, 8u, 1u}) check(cloud, leaf);
}

TEST(RankTree, IdenticalKeysMakeOneOversizedLeaf) {
  Particles cloud = test::particle_cloud(3000, 6);
  // 40 particles on one point (identical keys), as overlapping particles of a bad set-up.
  auto x = cloud.vec(Field::position);
  for (std::size_t i = 100; i < 140; ++i) {
    x.x[i] = 0.25;
    x.y[i] = -0.125;
    x.z[i] = 0.5;
  }
  check(cloud, 16);
}

}  // namespace
