#pragma once
// SPH halos: the particles of other ranks that this rank's particles may interact with. A
// rank's pair loops sum, for each of its particles, the terms of every particle within reach
// in (key, ID) order (the candidate lists of tree/neighbour_search.hpp are ascending), so they
// give the serial run's bits exactly when the rank holds, beside its own, every particle of
// the run within reach of one of them, in the same global order. Halos are found leaf by leaf
// on the global key tree (key_tree.hpp) from the leaves' tight boxes and largest support
// radii, as Cornerstone finds them from its octree's node boxes (Keller et al. 2023), and a
// leaf is sent whole.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/parallel/domains.hpp"

namespace sph::parallel {

/// The period of each axis (0: open), for the halos across a periodic box's faces; the pair
/// loops then take minimum-image separations (tree/boundary.hpp).
using Period = std::array<double, 3>;

/// The tight box of a leaf's particles and their largest support radius H.
struct LeafExtent {
  std::array<double, 3> lo, hi;
  double h_max;
  bool empty() const { return lo[0] > hi[0]; }
};

/// The extents of every leaf of `tree` over all ranks: each rank measures the leaves' particles
/// it holds (`sorted_keys` ascending, positions and support radii `support` beside them) and
/// the extents are combined exactly (min, max). Leaves without particles are empty. Collective.
std::vector<LeafExtent> leaf_extents(const KeyTree& tree,
                                     std::span<const std::uint64_t> sorted_keys,
                                     ConstVec3Span position, std::span<const double> support,
                                     const Communicator& comm);

/// This rank's own leaves' extents and, of the other ranks' leaves, those within reach of this
/// rank's box (the union of its leaves, with their largest support): all that exchange_halos
/// needs, from the ranks near this one only (the others' leaves stay empty). Each rank's box
/// goes to all (7 numbers), each leaf's extent only to the ranks it may be a halo of.
/// `position`, `support` and `sorted_keys`: this rank's owned particles. Collective.
std::vector<LeafExtent> near_leaf_extents(const KeyTree& tree,
                                          std::span<const std::uint64_t> sorted_keys,
                                          ConstVec3Span position, std::span<const double> support,
                                          const Domains& domains, double reach,
                                          const Communicator& comm, const Period& period = {});

/// The leaves of other ranks' domains that rank `rank` needs: leaf B is needed if some leaf A
/// of `rank` lies closer to it than `reach` times the larger of their h_max (reach >= 1; the
/// density loop searches 1.1 H, so that h may grow without a new search). Ascending. The
/// domains must split the curve at leaf edges (split_by_cost's do).
std::vector<std::size_t> halo_leaves(const KeyTree& tree, std::span<const LeafExtent> extents,
                                     const Domains& domains, int rank, double reach,
                                     const Period& period = {});

/// Halo particles and the messages that carry them, per rank (halo_report below).
struct HaloCounts {
  std::vector<std::int64_t> particles;  ///< halo particles each rank receives
  std::vector<std::int64_t> leaves;     ///< halo leaves each rank receives
};
/// The halos of every rank of `domains` (for the decomposition report; exact integer counts).
HaloCounts halo_counts(const KeyTree& tree, std::span<const LeafExtent> extents,
                       const Domains& domains, double reach, const Period& period = {});

/// Where the halos of exchange_halos() came from and went to, in the merged order: what this
/// rank sent to rank r are its particles `send_to[r]`, what arrived from rank r sits at
/// `receive_at[r]` (both in the order of the messages), so that later values of the same
/// particles can follow them (Domain::refresh_halos).
struct HaloLists {
  std::vector<std::vector<std::size_t>> send_to, receive_at;
};

/// Exchange halos: afterwards `p` holds this rank's particles and its halos merged in (key, ID)
/// order, `keys` beside them, and `owned` marks its own (1) apart from the halos (0). On entry
/// `p` and `keys` hold exactly this rank's domain (after migrate; drop old halos first with
/// Particles::select(owned)). `extents`: every leaf's (leaf_extents), or this rank's and its
/// neighbours' (near_leaf_extents): the same halos. Collective.
void exchange_halos(Particles& p, std::vector<std::uint64_t>& keys,
                    std::vector<std::uint8_t>& owned, const KeyTree& tree,
                    std::span<const LeafExtent> extents, const Domains& domains, double reach,
                    const Communicator& comm, HaloLists* lists = nullptr,
                    const Period& period = {});

}  // namespace sph::parallel
