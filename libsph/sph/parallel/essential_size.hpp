#pragma once
// How much of the serial octree and its particles one rank's locally essential tree holds
// (distributed_gravity.hpp), counted on the serial tree in one process: the top (the nodes
// spanning ranks and their children), its own subtrees and particles, and of the others'
// every child of a node its walks open and the particles of the leaves they read. For the
// decomposition report's P virtual ranks and as the MPI tests' count of what a real run holds.
#include <cstdint>
#include <span>
#include <vector>

#include "sph/gravity/tree_walk.hpp"
#include "sph/tree/octree.hpp"

namespace sph::parallel {

struct EssentialSize {
  std::uint64_t nodes = 0, particles = 0;
};

/// Rank `rank`'s share, where rank r holds the particles [offsets[r], offsets[r + 1]) of the
/// tree's order and `marks` are gravity::probe_walks's for the rank's sink groups.
EssentialSize essential_size(std::span<const tree::Node> nodes, std::span<const std::uint8_t> marks,
                             std::span<const std::int64_t> offsets, int rank);

/// Every rank's, walking each rank's sink groups (`groups`: the serial walk's, split, in
/// particle order; `walk` over the tree's particles) over `tree` with `config`; `relative`:
/// with old accelerations.
std::vector<EssentialSize> essential_sizes(const gravity::TreeWalk& walk,
                                           const gravity::WalkTree& tree,
                                           std::span<const tree::Node> groups,
                                           const gravity::GravityConfig& config, bool relative,
                                           std::span<const std::int64_t> offsets);

}  // namespace sph::parallel
