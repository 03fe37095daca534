#pragma once
// Friends-of-friends (Davis, Efstathiou, Frenk & White 1985): particles closer than a linking
// length are friends; clumps are the connected components. The linking length is set by the
// particles' smoothing lengths, so that it follows the local resolution in a body and in its
// debris:
//   i and j are linked  <=>  |r_ij| < b (h_i + h_j) / 2        (strict; default b = 1.0)
// with h in SWIFT's convention (docs/ARCHITECTURE.md), or |r_ij| < L for an absolute length.
// b = 1 joins particles within about one mean spacing times eta (~1.2-1.5), which keeps a
// body in one piece and separates fragments a few spacings apart. Candidate pairs come from
// the octree's symmetric neighbour walk (sph/tree/neighbour_search.hpp) with support b h,
// which holds every pair with |r_ij| < max(b h_i, b h_j) >= b (h_i + h_j) / 2; the union-find
// is lock-free (union by index with compare-and-swap, Anderson & Woll 1991), so the walk runs
// on all threads. O(N log N).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"

namespace sph::analysis {

struct LinkRule {
  double b = 1.0;                   ///< linking length in units of (h_i + h_j) / 2
  std::optional<double> absolute;   ///< if set, the linking length in metres (h ignored)
};

/// The pair rule above, shared by the tree version and its brute-force twin so that both
/// decide edge cases (a pair exactly at the linking length: not linked) identically.
inline bool fof_linked(double dx, double dy, double dz, double link) {
  return dx * dx + dy * dy + dz * dz < link * link;
}
inline double fof_link_length(const LinkRule& rule, double h_i, double h_j) {
  return rule.absolute ? *rule.absolute : 0.5 * rule.b * (h_i + h_j);
}

/// Group label per particle: the smallest particle index in its group (so labels do not
/// depend on the order in which links were found). `h` may be empty with an absolute rule.
/// Throws InputError("--link", ...) for a non-positive or non-finite linking length.
std::vector<std::uint32_t> friends_of_friends(ConstVec3Span position, std::span<const double> h,
                                              const LinkRule& rule);

/// The O(N^2) twin for tests: every pair tested with fof_linked.
std::vector<std::uint32_t> friends_of_friends_brute_force(ConstVec3Span position,
                                                          std::span<const double> h,
                                                          const LinkRule& rule);

}  // namespace sph::analysis
