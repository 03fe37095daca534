#pragma once
// This rank's part of the serial run's octree over every rank's particles (issue 22), the
// base of the locally essential tree that gravity walks over ranks. tree::Octree's nodes are a
// function of the sorted keys alone (a node splits where the next octal digit changes, levels
// with one occupied octant skipped, leaves of at most leaf_size), and the ranks' particles
// concatenated in rank order are the serial order, so the tree splits into
//   - the top: the nodes whose particles lie on several ranks ("shared"), built collectively
//     by summing each one's octant counts over the ranks (integers: exact), and their
//     children that lie on one rank ("local roots"); every rank holds the same top;
//   - below each local root, its owner's subtree, built by the owner alone (tree::subdivide)
//     and held by it alone.
// A local root of another rank is held for its box, largest support and moments only
// (tree::Node::pruned); what of its subtree a rank's walks need comes from the owner
// (distributed_gravity.cpp). Memory per rank is its share of the nodes plus the top, whose
// size grows with the rank count and the tree's depth, not with N. Node ranges are global
// indices; boxes, supports and moments are the serial tree's bit for bit (the owner computes
// a subtree with the serial arithmetic, the shared nodes combine their children in the
// serial order).
#include <cstdint>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/gravity/moments.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/tree/octree.hpp"

namespace sph::parallel {

/// The rank holding global index j when rank r holds [offsets[r], offsets[r + 1]).
int rank_holding(std::span<const std::int64_t> offsets, std::uint64_t j);
/// Whether the particles [first, last) (not empty) lie on more than one rank.
bool spans_ranks(std::span<const std::int64_t> offsets, std::uint64_t first, std::uint64_t last);

struct RankTree {
  /// [0, top_count): the top, the same on every rank but for the local roots' children;
  /// [top_count, own_end): this rank's subtrees; later entries: nodes received from owners.
  std::vector<tree::Node> nodes;
  gravity::Moments moments;
  std::size_t top_count = 0, own_end = 0;
  /// Per top node: the rank that holds all its particles, or -1 (shared).
  std::vector<std::int32_t> top_owner;
  /// Rank r holds the global indices [offsets[r], offsets[r + 1]).
  std::vector<std::int64_t> offsets;
  int rank = 0;

  std::size_t first_local() const { return static_cast<std::size_t>(offsets[rank]); }
  std::size_t local_count() const {
    return static_cast<std::size_t>(offsets[rank + 1] - offsets[rank]);
  }
  /// Whether node k is this rank's (a local root of its, or below one).
  bool owns(std::size_t k) const { return k < top_count ? top_owner[k] == rank : k < own_end; }
  /// The rank holding global index j.
  int owner_of(std::uint64_t j) const;
  /// This rank's leaves (node indices) in particle order.
  std::vector<std::uint32_t> own_leaves() const;
};

/// The tree over every rank's `sorted_keys` (this rank's particles in the global (key, ID)
/// order, keys of the global box; positions, masses and radii beside them), as
/// tree::Octree::build with `leaf_size` and H = radius_factor * radius, with the tree code's
/// moments. Throws std::logic_error if a leaf spans two ranks (domains not split at key-tree
/// leaves of at least leaf_size). Collective.
RankTree build_rank_tree(std::span<const std::uint64_t> sorted_keys, ConstVec3Span position,
                         std::span<const double> mass, std::span<const double> radius,
                         double radius_factor, std::uint32_t leaf_size, const Communicator& comm);

}  // namespace sph::parallel
