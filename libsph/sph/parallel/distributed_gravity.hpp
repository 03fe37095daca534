#pragma once
// Self-gravity over MPI ranks by the tree code, with the serial run's bits (issue 22), on a
// locally essential tree: every rank holds the top of the serial octree and its own subtrees
// (rank_tree.hpp); it walks the serial sink groups that hold its particles
// (gravity/tree_walk.hpp) and receives from the other ranks the pieces of their subtrees
// those walks open (essential_tree.hpp). In three rounds:
//   1. the other ranks' part of a group that straddles a domain boundary (a group is whole
//      subtrees or merged siblings, so its leaves may lie in two domains), whole: its
//      particles' supports split it as the serial run does, their old accelerations give its
//      relative criterion;
//   2. probes (gravity::Probe) of clusters of the groups to every rank, which answers which
//      of them reach its subtrees; the groups of those clusters send their own probes there,
//      and the owner walks them over its subtrees (the walks' own decisions) and sends every
//      child of a node they open, pruned where they stop, with the particles of the leaves
//      they read (positions, masses, h, with the grad-h terms Omega and rho);
//   3. with the grad-h terms, the owners' zeta / Omega of the near leaves among them.
// Each rank then sums its own active particles over a tree whose visited nodes carry the
// serial data in the serial child order, so every decision and source list is the serial
// one, and the potential energy is an exact sum. A rank holds its share of the nodes and
// particles, the top, and of the others' exactly what its walks test and read
// (tests/mpi/gravity.cpp counts it); a walk that would open a pruned node stops loudly.
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/parallel/communicator.hpp"

namespace sph::parallel {

/// compute_gravity's tree mode for this rank's particles (in the global (key, ID) order, after
/// the Domain's decomposition, with their `keys` of the global box) among every rank's: the
/// arguments as compute_gravity's, this rank's entries only; the result of each active
/// particle equals the serial call's bit for bit, and the counters and potential energy are
/// every rank's summed. GravityMode::tree and direct (InputError otherwise). Collective.
gravity::GravityResult distributed_gravity(
    std::span<const std::uint64_t> keys, ConstVec3Span position, std::span<const double> mass,
    std::span<const double> h, const gravity::GravityConfig& config, Vec3Span acc_out,
    std::span<double> potential_out, ConstVec3Span previous_acc, const gravity::GradHTerms& grad_h,
    std::span<const std::uint8_t> active, const Communicator& comm);

}  // namespace sph::parallel
