#pragma once
// Self-gravity over MPI ranks by the tree code, with the serial run's bits (issue 22). Every
// rank holds the serial octree built collectively (global_octree.hpp) and its node moments
// (global_moments.hpp); it walks the serial sink groups that hold its particles
// (gravity/tree_walk.hpp) and fetches from their owners the leaves those walks open. In
// three rounds:
//   1. the other ranks' part of a group that straddles a domain boundary (a group is whole
//      subtrees or merged siblings, so its leaves may lie in two domains): its particles'
//      supports split it as the serial run does, their old accelerations give its relative
//      criterion;
//   2. the leaves the groups' walks open (a dry walk with the same decisions): positions,
//      masses, smoothing lengths, and with the grad-h terms Omega and rho;
//   3. with the grad-h terms, the owners' zeta / Omega of the near leaves among them.
// Each rank then sums its own active particles; the leaves' particles sit in its arrays in
// the global order, so every source list is the serial one, and the potential energy is an
// exact sum. What a rank receives is the leaves its walks open and nothing else, but every
// rank still holds the whole node array (O(N / 16) nodes): pruning it to a locally essential
// tree is the next step.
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
/// every rank's summed. Only GravityMode::tree (InputError otherwise). Collective.
gravity::GravityResult distributed_gravity(
    std::span<const std::uint64_t> keys, ConstVec3Span position, std::span<const double> mass,
    std::span<const double> h, const gravity::GravityConfig& config, Vec3Span acc_out,
    std::span<double> potential_out, ConstVec3Span previous_acc, const gravity::GradHTerms& grad_h,
    std::span<const std::uint8_t> active, const Communicator& comm);

}  // namespace sph::parallel
