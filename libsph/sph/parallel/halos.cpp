#include "sph/parallel/halos.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "sph/parallel/migration.hpp"

namespace sph::parallel {
namespace {
// Squared gap between two boxes; along a periodic axis (period > 0) the nearest image's.
double gap2(const LeafExtent& a, const LeafExtent& b, const Period& period) {
  double g2 = 0;
  for (int c = 0; c < 3; ++c) {
    auto gap = [&](double shift) {
      return std::max({0.0, a.lo[c] - (b.hi[c] + shift), (b.lo[c] + shift) - a.hi[c]});
    };
    double g = gap(0);
    if (period[c] > 0) g = std::min({g, gap(period[c]), gap(-period[c])});
    g2 += g * g;
  }
  return g2;
}

// Leaf i's owner for domains split at leaf edges.
std::vector<int> leaf_owners(const KeyTree& tree, const Domains& domains) {
  std::vector<int> owner(tree.leaf_count());
  for (std::size_t i = 0; i < owner.size(); ++i) owner[i] = domains.owner(tree.leaves[i]);
  for (std::size_t r = 0; r < domains.bounds.size(); ++r)
    if (!std::binary_search(tree.leaves.begin(), tree.leaves.end(), domains.bounds[r]))
      throw std::invalid_argument("halo_leaves: a domain boundary inside a leaf");
  return owner;
}

LeafExtent empty_extent() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return LeafExtent{{inf, inf, inf}, {-inf, -inf, -inf}, 0};
}

void grow(LeafExtent& around, const LeafExtent& e) {
  for (int c = 0; c < 3; ++c) {
    around.lo[c] = std::min(around.lo[c], e.lo[c]);
    around.hi[c] = std::max(around.hi[c], e.hi[c]);
  }
  around.h_max = std::max(around.h_max, e.h_max);
}

// Whether B lies within reach of box A (with A's h_max: the largest of what A stands for).
bool within_reach(const LeafExtent& a, const LeafExtent& b, double reach, const Period& period) {
  const double r = reach * std::max(a.h_max, b.h_max);
  return gap2(a, b, period) < r * r;
}

// The leaves among `candidates` (ascending) that lie within reach of one of `mine` (rank's
// leaves, ascending along the curve).
std::vector<std::size_t> within_reach_of(const std::vector<std::size_t>& mine,
                                         const std::vector<std::size_t>& candidates,
                                         std::span<const LeafExtent> extents, double reach,
                                         const Period& period) {
  // This rank's leaves in runs of consecutive ones (close along the curve, so their union
  // box is tight), each with its union box: a leaf of another rank is tested against a
  // run's box first and against the run's leaves only if that box is within reach. The
  // test is the same (a union box within reach is necessary for any of its leaves).
  constexpr std::size_t run_length = 16;
  std::vector<std::size_t> halo;
  if (mine.empty()) return halo;
  std::vector<LeafExtent> runs;
  LeafExtent around = empty_extent();
  for (std::size_t k = 0; k < mine.size(); k += run_length) {
    LeafExtent box = empty_extent();
    for (std::size_t j = k; j < std::min(mine.size(), k + run_length); ++j)
      grow(box, extents[mine[j]]);
    runs.push_back(box);
    grow(around, box);
  }
  for (const std::size_t b : candidates) {
    const LeafExtent& B = extents[b];
    if (!within_reach(around, B, reach, period)) continue;
    bool needed = false;
    for (std::size_t run = 0; run < runs.size() && !needed; ++run) {
      if (!within_reach(runs[run], B, reach, period)) continue;
      const std::size_t end = std::min(mine.size(), (run + 1) * run_length);
      for (std::size_t j = run * run_length; j < end && !needed; ++j)
        needed = within_reach(extents[mine[j]], B, reach, period);
    }
    if (needed) halo.push_back(b);
  }
  return halo;
}

// Each rank's known leaves with particles, ascending.
std::vector<std::vector<std::size_t>> leaves_by_rank(const std::vector<int>& owner,
                                                     std::span<const LeafExtent> extents,
                                                     int ranks) {
  std::vector<std::vector<std::size_t>> by(static_cast<std::size_t>(ranks));
  for (std::size_t i = 0; i < owner.size(); ++i)
    if (!extents[i].empty()) by[static_cast<std::size_t>(owner[i])].push_back(i);
  return by;
}

std::vector<std::size_t> needed_by(const std::vector<int>& owner,
                                   std::span<const LeafExtent> extents, int rank, double reach,
                                   const Period& period) {
  std::vector<std::size_t> mine, others;
  for (std::size_t i = 0; i < owner.size(); ++i)
    if (!extents[i].empty()) (owner[i] == rank ? mine : others).push_back(i);
  return within_reach_of(mine, others, extents, reach, period);
}
}  // namespace

std::vector<LeafExtent> leaf_extents(const KeyTree& tree,
                                     std::span<const std::uint64_t> sorted_keys,
                                     ConstVec3Span position, std::span<const double> support,
                                     const Communicator& comm) {
  const std::size_t leaves = tree.leaf_count();
  constexpr double inf = std::numeric_limits<double>::infinity();
  // lo (3 per leaf) reduced by min; -hi and -h_max (4 per leaf) also by min: one reduction.
  std::vector<double> mins(7 * leaves, inf);
  std::size_t at = 0;
  for (std::size_t i = 0; i < leaves; ++i) {
    const std::size_t end = first_at_or_after(sorted_keys, tree.leaves[i + 1]);
    for (std::size_t k = at; k < end; ++k) {
      for (int c = 0; c < 3; ++c) {
        mins[7 * i + c] = std::min(mins[7 * i + c], position[c][k]);
        mins[7 * i + 3 + c] = std::min(mins[7 * i + 3 + c], -position[c][k]);
      }
      mins[7 * i + 6] = std::min(mins[7 * i + 6], -support[k]);
    }
    at = end;
  }
  comm.min(mins);
  std::vector<LeafExtent> extents(leaves);
  for (std::size_t i = 0; i < leaves; ++i) {
    for (int c = 0; c < 3; ++c) {
      extents[i].lo[c] = mins[7 * i + c];
      extents[i].hi[c] = -mins[7 * i + 3 + c];
    }
    extents[i].h_max = mins[7 * i + 6] == inf ? 0.0 : -mins[7 * i + 6];
  }
  return extents;
}

std::vector<LeafExtent> near_leaf_extents(const KeyTree& tree,
                                          std::span<const std::uint64_t> sorted_keys,
                                          ConstVec3Span position, std::span<const double> support,
                                          const Domains& domains, double reach,
                                          const Communicator& comm, const Period& period) {
  const Communicator one;
  std::vector<LeafExtent> extents = leaf_extents(tree, sorted_keys, position, support, one);
  if (!comm.distributed()) return extents;
  const auto owner = leaf_owners(tree, domains);
  // This rank's box: the union of its leaves, with their largest support (7 numbers per rank).
  LeafExtent box = empty_extent();
  std::vector<std::size_t> own;
  for (std::size_t i = 0; i < extents.size(); ++i) {
    if (extents[i].empty()) continue;
    if (owner[i] != comm.rank())
      throw std::invalid_argument("near_leaf_extents: a particle outside this rank's domain");
    grow(box, extents[i]);
    own.push_back(i);
  }
  const std::vector<double> mine{box.lo[0], box.lo[1], box.lo[2], box.hi[0],
                                 box.hi[1], box.hi[2], box.h_max};
  const std::vector<double> boxes = comm.gather_all(mine);
  // To each rank the leaves within reach of its box (a leaf within reach of one of its leaves
  // is within reach of their union, whose support is the largest): index and extent.
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<std::vector<std::byte>> send(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    if (static_cast<int>(r) == comm.rank()) continue;
    const double* b = &boxes[7 * r];
    const LeafExtent theirs{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}, b[6]};
    if (theirs.empty()) continue;
    for (const std::size_t i : own) {
      if (!within_reach(theirs, extents[i], reach, period)) continue;
      const std::uint64_t index = i;
      const auto* ip = reinterpret_cast<const std::byte*>(&index);
      const auto* ep = reinterpret_cast<const std::byte*>(&extents[i]);
      send[r].insert(send[r].end(), ip, ip + sizeof index);
      send[r].insert(send[r].end(), ep, ep + sizeof(LeafExtent));
    }
  }
  constexpr std::size_t record = sizeof(std::uint64_t) + sizeof(LeafExtent);
  for (const auto& got : comm.exchange(send)) {
    if (got.size() % record != 0)
      throw std::runtime_error("near_leaf_extents: a message of partial records");
    for (std::size_t at = 0; at < got.size(); at += record) {
      std::uint64_t index = 0;
      std::memcpy(&index, got.data() + at, sizeof index);
      if (index >= extents.size())
        throw std::runtime_error("near_leaf_extents: a leaf index outside the tree");
      std::memcpy(&extents[index], got.data() + at + sizeof index, sizeof(LeafExtent));
    }
  }
  return extents;
}

std::vector<std::size_t> halo_leaves(const KeyTree& tree, std::span<const LeafExtent> extents,
                                     const Domains& domains, int rank, double reach,
                                     const Period& period) {
  if (extents.size() != tree.leaf_count())
    throw std::invalid_argument("halo_leaves: one extent per leaf expected");
  return needed_by(leaf_owners(tree, domains), extents, rank, reach, period);
}

HaloCounts halo_counts(const KeyTree& tree, std::span<const LeafExtent> extents,
                       const Domains& domains, double reach, const Period& period) {
  const auto owner = leaf_owners(tree, domains);
  HaloCounts h;
  for (int r = 0; r < domains.ranks(); ++r) {
    const auto halo = needed_by(owner, extents, r, reach, period);
    std::int64_t n = 0;
    for (std::size_t b : halo) n += tree.counts[b];
    h.particles.push_back(n);
    h.leaves.push_back(static_cast<std::int64_t>(halo.size()));
  }
  return h;
}

void exchange_halos(Particles& p, std::vector<std::uint64_t>& keys,
                    std::vector<std::uint8_t>& owned, const KeyTree& tree,
                    std::span<const LeafExtent> extents, const Domains& domains, double reach,
                    const Communicator& comm, HaloLists* lists, const Period& period) {
  if (keys.size() != p.size()) throw std::invalid_argument("exchange_halos: one key each");
  const auto owner = leaf_owners(tree, domains);
  const auto ranks = static_cast<std::size_t>(comm.size());
  // What every other rank needs of this rank's leaves: this rank decides it from the other's
  // leaves it knows (all, or those near it: near_leaf_extents), so no request message is
  // needed. The test is symmetric in the two leaves, so the other rank would decide the same.
  const auto known = leaves_by_rank(owner, extents, comm.size());
  const auto& own_leaves = known[static_cast<std::size_t>(comm.rank())];
  std::vector<std::vector<std::size_t>> send_index(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    if (static_cast<int>(r) == comm.rank() || known[r].empty()) continue;
    for (std::size_t b : within_reach_of(known[r], own_leaves, extents, reach, period)) {
      const std::size_t lo = first_at_or_after(keys, tree.leaves[b]);
      const std::size_t hi = first_at_or_after(keys, tree.leaves[b + 1]);
      for (std::size_t k = lo; k < hi; ++k) send_index[r].push_back(k);
    }
  }
  const std::size_t own = p.size();
  const std::vector<std::size_t> halo_sizes = deliver(p, keys, send_index, p, keys, comm);
  // Merge into (key, ID) order, carrying the ownership marks.
  const auto order = key_and_id_order(keys, std::as_const(p).integer(Field::particle_id));
  p.permute(order);
  std::vector<std::uint64_t> sorted(order.size());
  std::vector<std::size_t> new_position(order.size());
  owned.assign(order.size(), 0);
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted[i] = keys[order[i]];
    owned[i] = order[i] < own ? 1 : 0;
    new_position[order[i]] = i;
  }
  keys = std::move(sorted);
  if (lists == nullptr) return;
  lists->send_to.assign(ranks, {});
  lists->receive_at.assign(ranks, {});
  std::size_t arrived = own;
  for (std::size_t r = 0; r < ranks; ++r) {
    for (std::size_t k : send_index[r]) lists->send_to[r].push_back(new_position[k]);
    // deliver() appended rank r's particles after those of ranks before it.
    const std::size_t n = halo_sizes[r];
    for (std::size_t k = 0; k < n; ++k) lists->receive_at[r].push_back(new_position[arrived + k]);
    arrived += n;
  }
}

}  // namespace sph::parallel
