// SPH halos on real ranks (run on 1-4 by ctest): after migration and the halo exchange, the
// neighbours of every particle a rank owns, found among what the rank holds, are exactly the
// brute-force neighbours in the whole cloud (|r_ij| < max(H_i, H_j), the symmetric force
// loop's reach), in the same (key, ID) order; also after h grows within the search margin,
// and after it grows past it and the halos are found again.
#include "sph/parallel/halos.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>

#include "sph/core/sfc.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/parallel/domain.hpp"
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

constexpr double support_factor = 4.0;  // H = 4 h: ~30 neighbours in the cloud's target

std::vector<double> supports(const Particles& p, double grow) {
  std::vector<double> H(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    H[i] = grow * support_factor * p.real(Field::smoothing_length)[i];
  return H;
}

// IDs of the particles within max(H_i, H_j) of particle i, in the set's order.
std::vector<std::int64_t> brute_neighbours(const Particles& p, const std::vector<double>& H,
                                           std::size_t i) {
  const auto x = p.vec(Field::position);
  std::vector<std::int64_t> out;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double dx = x.x[i] - x.x[j], dy = x.y[i] - x.y[j], dz = x.z[i] - x.z[j];
    const double reach = std::max(H[i], H[j]);
    if (dx * dx + dy * dy + dz * dz < reach * reach)
      out.push_back(p.integer(Field::particle_id)[j]);
  }
  return out;
}

// Each particle's neighbours on this rank against the whole cloud's; the count of owned
// particles whose lists differ.
int mismatches(const Particles& held, const std::vector<std::uint8_t>& owned, double grow,
               const Particles& all_sorted, const std::map<std::int64_t, std::size_t>& where) {
  const auto H = supports(held, grow);
  const auto H_all = supports(all_sorted, grow);
  int bad = 0;
  for (std::size_t i = 0; i < held.size(); ++i) {
    if (!owned[i]) continue;
    const std::size_t g = where.at(held.integer(Field::particle_id)[i]);
    if (brute_neighbours(held, H, i) != brute_neighbours(all_sorted, H_all, g)) ++bad;
  }
  return bad;
}

TEST(Halos, NeighbourListsEqualTheWholeSets) {
  const Particles all = test::particle_cloud(3000, 8);
  Particles all_sorted = all;
  const BoundingBox box = bounding_box(std::as_const(all).vec(Field::position));
  std::vector<std::uint64_t> all_keys =
      morton_keys(std::as_const(all_sorted).vec(Field::position), box);
  sort_by_key_and_id(all_sorted, all_keys);
  std::map<std::int64_t, std::size_t> where;
  for (std::size_t i = 0; i < all_sorted.size(); ++i)
    where[all_sorted.integer(Field::particle_id)[i]] = i;

  // Rank r starts with every particle whose index is r mod P; then the decomposition.
  test::Decomposed d = test::decomposed_share(all, box, 32, world());
  Particles& p = d.particles;
  std::vector<std::uint64_t>& keys = d.keys;
  const KeyTree& tree = d.tree;
  const Domains& domains = d.domains;
  const std::size_t own = p.size();

  // Halos for the density loop's reach (1.1 H), then h grows by 10%: still complete.
  auto extents =
      leaf_extents(tree, keys, std::as_const(p).vec(Field::position), supports(p, 1.0), world());
  // The extents of this rank's neighbours only (what a run's Domain uses) give the same halos,
  // from no more leaves than every rank's.
  {
    Particles q = p;
    std::vector<std::uint64_t> q_keys = keys;
    std::vector<std::uint8_t> q_owned;
    const auto near = near_leaf_extents(tree, q_keys, std::as_const(q).vec(Field::position),
                                        supports(q, 1.0), domains, 1.1, world());
    std::size_t known = 0, all_known = 0;
    for (std::size_t i = 0; i < near.size(); ++i) {
      known += !near[i].empty();
      all_known += !extents[i].empty();
      if (!near[i].empty()) {
        EXPECT_EQ(std::memcmp(&near[i], &extents[i], sizeof(LeafExtent)), 0) << "leaf " << i;
      }
    }
    EXPECT_LE(known, all_known);
    exchange_halos(q, q_keys, q_owned, tree, near, domains, 1.1, world());
    Particles r = p;
    std::vector<std::uint64_t> r_keys = keys;
    std::vector<std::uint8_t> r_owned;
    exchange_halos(r, r_keys, r_owned, tree, extents, domains, 1.1, world());
    EXPECT_EQ(q_keys, r_keys);
    EXPECT_EQ(q_owned, r_owned);
    const auto qi = std::as_const(q).integer(Field::particle_id);
    const auto ri = std::as_const(r).integer(Field::particle_id);
    EXPECT_TRUE(std::equal(qi.begin(), qi.end(), ri.begin(), ri.end()));
    if (world().root()) std::printf("leaf extents known to rank 0: %zu of %zu\n", known, all_known);
  }
  std::vector<std::uint8_t> owned;
  exchange_halos(p, keys, owned, tree, extents, domains, 1.1, world());
  EXPECT_EQ(static_cast<std::size_t>(std::count(owned.begin(), owned.end(), 1)), own);
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  if (world().size() > 1) {
    EXPECT_GT(p.size(), own);  // a two-body cloud split in P has neighbours across the cuts
  }
  EXPECT_EQ(mismatches(p, owned, 1.0, all_sorted, where), 0) << "rank " << world().rank();
  EXPECT_EQ(mismatches(p, owned, 1.1, all_sorted, where), 0) << "rank " << world().rank();

  // h grows by 60%: these halos miss neighbours (on more than one rank) until found again.
  const int missing = mismatches(p, owned, 1.6, all_sorted, where);
  if (world().size() > 1) {
    EXPECT_GT(world().sum(std::int64_t{missing}), 0);
  }
  p.select(owned);
  std::vector<std::uint64_t> own_keys;
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (owned[i]) own_keys.push_back(keys[i]);
  keys = own_keys;
  extents =
      leaf_extents(tree, keys, std::as_const(p).vec(Field::position), supports(p, 1.6), world());
  exchange_halos(p, keys, owned, tree, extents, domains, 1.0, world());
  EXPECT_EQ(mismatches(p, owned, 1.6, all_sorted, where), 0) << "rank " << world().rank();

  // The halo report of one process (virtual ranks) counts what the real exchange delivered.
  const Communicator one;
  const auto virtual_extents =
      leaf_extents(tree, all_keys, std::as_const(all_sorted).vec(Field::position),
                   supports(all_sorted, 1.6), one);
  const HaloCounts counts = halo_counts(tree, virtual_extents, domains, 1.0);
  EXPECT_EQ(counts.particles[static_cast<std::size_t>(world().rank())],
            static_cast<std::int64_t>(p.size() - own));
}

}  // namespace

namespace {
// The run's Domain (parallel/domain.hpp): values of the owners reach their halo copies
// (refresh_values), and the copies' values come back to their owners as the smallest
// (reduce_min_to_owners, the time-step limiter's wake-ups): checked against the IDs every
// rank holds as halos.
TEST(Domain, ValuesReachTheHalosAndTheSmallestComesBack) {
  const Particles all = test::particle_cloud(3000, 9);
  Particles p = test::round_robin_share(all, world());
  Domain domain(world());
  domain.decompose(p);
  domain.exchange_halos(p, supports(p, 1.0));
  const auto owned = domain.owned();
  const auto id = std::as_const(p).integer(Field::particle_id);
  // Owners' values: a function of the ID; the halos must receive exactly it.
  std::vector<double> values(p.size(), -1.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (owned[i]) values[i] = 0.5 * static_cast<double>(id[i]);
  domain.refresh_values(values);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < p.size(); ++i) wrong += values[i] != 0.5 * static_cast<double>(id[i]);
  EXPECT_EQ(wrong, 0u) << "rank " << world().rank();
  // Each halo copy says which rank holds it; an owner keeps the smallest such rank.
  std::vector<std::int8_t> holder(p.size(), std::int8_t{100});
  std::vector<std::int64_t> halo_ids;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!owned[i]) {
      holder[i] = static_cast<std::int8_t>(world().rank());
      halo_ids.push_back(id[i]);
    }
  domain.reduce_min_to_owners(holder);
  // Every rank's halo IDs, with the rank (in rank order: the first holder is the smallest).
  const auto counts =
      world().gather_all(std::vector<std::int64_t>{static_cast<std::int64_t>(halo_ids.size())});
  const auto ids = world().gather_all(halo_ids);
  std::map<std::int64_t, int> first_holder;
  std::size_t at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r)
    for (std::int64_t k = 0; k < counts[r]; ++k, ++at)
      first_holder.emplace(ids[at], static_cast<int>(r));
  std::size_t mismatched = 0, shared = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!owned[i]) continue;
    const auto it = first_holder.find(id[i]);
    const int expected = it == first_holder.end() ? 100 : it->second;
    shared += it != first_holder.end();
    mismatched += holder[i] != expected;
  }
  EXPECT_EQ(mismatched, 0u) << "rank " << world().rank();
  if (world().size() > 1) {
    EXPECT_GT(world().sum(static_cast<std::int64_t>(shared)), 0);
  }
  const auto own = static_cast<std::size_t>(std::count(owned.begin(), owned.end(), 1));
  domain.drop_halos(p);
  EXPECT_EQ(p.size(), own);
}
}  // namespace
