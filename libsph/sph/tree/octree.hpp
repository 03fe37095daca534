#pragma once
// Octree over particles kept in Morton (Z-curve) order, built top-down from the Morton keys
// the way Cornerstone's linear octree is (Keller et al. 2023, "Cornerstone: Octree
// construction algorithms for scalable particle simulations", PASC'23): a node is a
// contiguous index range whose keys share a prefix; its children split the range where the
// next octal digit of the key changes (binary search, no particle moves). Levels where all
// particles fall into one octant are skipped, so the tree has no chains of single children.
//
// Each node carries the *tight* bounding box of its particles and the largest support radius
// H among them. All searches use only these, never the geometric cell, so results are exact
// whatever the order of the particles: an order that has drifted since the last
// sort_by_morton only costs efficiency, never correctness (refit() relies on this).
//
// Children of a node are contiguous in the node array and always have larger indices than
// their parent (breadth-first allocation), so moments can be accumulated in one reverse pass.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"

namespace sph::tree {

struct Node {
  std::array<double, 3> lo, hi;  ///< tight bounding box of the node's particles
  double h_max;                  ///< largest support radius H = factor * h of its particles
  std::uint32_t first, last;     ///< particle index range [first, last)
  std::uint32_t child;           ///< index of the first child (children are contiguous)
  std::uint32_t nchild;          ///< number of children; 0 for a leaf
  bool leaf() const { return nchild == 0; }
  /// A node held for its box and moments only (over MPI ranks: another rank's, whose
  /// children or particles this rank does not hold); a walk must never open it.
  bool pruned() const { return nchild == 0 && child == pruned_child; }
  std::uint32_t count() const { return last - first; }
  static constexpr std::uint32_t pruned_child = 0xffffffffu;
};

/// Grow `into`'s tight box and largest support to cover `other`'s (min and max: exact).
inline void enclose(Node& into, const Node& other) {
  for (int c = 0; c < 3; ++c) {
    into.lo[c] = std::min(into.lo[c], other.lo[c]);
    into.hi[c] = std::max(into.hi[c], other.hi[c]);
  }
  into.h_max = std::max(into.h_max, other.h_max);
}

/// Squared gap between the tight boxes of two nodes (0 if they overlap).
inline double box_gap2(const Node& a, const Node& b) {
  double gap2 = 0;
  for (int c = 0; c < 3; ++c) {
    const double gap = std::max({0.0, a.lo[c] - b.hi[c], b.lo[c] - a.hi[c]});
    gap2 += gap * gap;
  }
  return gap2;
}

/// Whether every particle pair between two nodes is farther apart than both particles'
/// support radii: the boxes do not touch and their gap is at least the larger h_max.
inline bool beyond_supports(const Node& a, const Node& b) {
  const double gap2 = box_gap2(a, b);
  const double hs = std::max(a.h_max, b.h_max);
  return gap2 > 0 && gap2 >= hs * hs;
}

/// Whether `node` holds a particle marked non-zero in `mask` (an empty mask marks all): the
/// pair loops skip a group without an active particle (individual time steps).
inline bool any_marked(const Node& node, std::span<const std::uint8_t> mask) {
  if (mask.empty()) return true;
  for (std::uint32_t i = node.first; i < node.last; ++i)
    if (mask[i]) return true;
  return false;
}

class Octree {
 public:
  /// Build over `position` (expected in Morton order, see sph::sort_by_morton). `radius`
  /// may be empty (h_max = 0) or hold one value per particle; the support radius is
  /// H = radius_factor * radius[i] (e.g. h and gamma_K). Leaves hold at most `leaf_size`
  /// particles unless they share one Morton cell at the finest level.
  void build(ConstVec3Span position, std::span<const double> radius, double radius_factor,
             std::uint32_t leaf_size = 16);
  /// The same with the Morton keys already computed (sph::sort_by_morton's `sorted_keys`:
  /// those of the positions' bounding box), so a step keys its positions once.
  void build(ConstVec3Span position, const std::vector<std::uint64_t>& keys,
             std::span<const double> radius, double radius_factor, std::uint32_t leaf_size = 16);
  /// New positions and radii with the same topology (cheap; exact; efficiency degrades as
  /// particles drift from their Morton order).
  void refit(ConstVec3Span position, std::span<const double> radius, double radius_factor);
  /// New radii only (e.g. inside the smoothing-length iteration).
  void update_radius(std::span<const double> radius, double radius_factor);

  const std::vector<Node>& nodes() const { return nodes_; }
  /// Leaf node indices in particle order.
  const std::vector<std::uint32_t>& leaves() const { return leaves_; }
  std::size_t particle_count() const { return n_; }
  /// Whether the Morton keys were sorted at the last build (diagnostic).
  bool was_sorted() const { return sorted_; }
  std::uint32_t leaf_size() const { return leaf_size_; }
  /// Bytes the tree holds (its nodes and leaf list, as allocated).
  std::size_t bytes() const {
    return nodes_.capacity() * sizeof(Node) + leaves_.capacity() * sizeof(std::uint32_t);
  }

 private:
  void fit_leaves(ConstVec3Span position, std::span<const double> radius, double factor,
                  bool boxes);
  void fit_internal(bool boxes);

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> leaves_;
  std::size_t n_ = 0;
  std::uint32_t leaf_size_ = 16;
  bool sorted_ = true;
};

/// A node to subdivide and the key level at which it splits next.
struct Subdivision {
  std::uint32_t node;
  int level;
};
/// Octree::build's subdivision: each of `roots` (nodes of `nodes`, ranges offset by
/// `key_offset` from the indices of the sorted `keys`), then their children breadth first,
/// appended to `nodes` (children contiguous, after their parents; boxes left unset). Over MPI
/// ranks a rank subdivides the serial tree's nodes inside its domain this way.
void subdivide(std::vector<Node>& nodes, std::span<const Subdivision> roots,
               std::span<const std::uint64_t> keys, std::uint32_t key_offset,
               std::uint32_t leaf_size);

/// A leaf's tight box (if `boxes`) and h_max = factor * its largest radius, from the particles
/// of its range less `offset` (the index of `position`'s first entry).
void fit_leaf(Node& nd, ConstVec3Span position, std::span<const double> radius, double factor,
              std::uint32_t offset = 0, bool boxes = true);
/// Node k's tight box (if `boxes`) and h_max from its children's (min and max: exact).
void fit_to_children(std::span<Node> nodes, std::size_t k, bool boxes = true);

/// Walk groups: whole subtrees of at most `group_size` particles, with runs of small
/// consecutive siblings merged up to `group_size`; in particle order, partitioning the
/// particles. Each carries its tight box and h_max (child/nchild are 0).
std::vector<Node> group_nodes(const Octree& tree, std::uint32_t group_size);
/// The same over a node array laid out as Octree's (a tree built collectively over ranks).
std::vector<Node> group_nodes(std::span<const Node> nodes, std::uint32_t group_size);

/// Default `ratio` of split_mixed_groups. Measured on a 1e6-particle giant impact after
/// contact (bench_neighbours_snapshot): the walks' distance tests 7.96e8 unsplit, 5.88e8 at 2,
/// 5.37e8 at 1.5, 4.81e8 at 1.25 with a third more groups and no faster walk. 1.5 leaves
/// relaxed iron/rock planets (h ratio ~1.47 across the core-mantle boundary) unsplit.
inline constexpr double default_split_ratio = 1.5;

/// Split every group whose largest support radius H = factor * radius[i] exceeds `ratio`
/// times its smallest into consecutive halves, recursively, until each piece is within the
/// ratio or holds one particle; pieces get their tight box and h_max, and stay in particle
/// order. A walk gives every member of a group the candidates of its widest member, so one
/// sparse particle (large h) in a group of compact ones multiplies the group's distance tests;
/// split, it walks alone. `ratio` <= 1 or an empty `radius` leaves the groups as they are.
std::vector<Node> split_mixed_groups(std::vector<Node> groups, ConstVec3Span position,
                                     std::span<const double> radius, double factor, double ratio);

/// Refresh each group's h_max from `radius` (box and range kept).
void refresh_group_radius(std::vector<Node>& groups, std::span<const double> radius, double factor);

}  // namespace sph::tree
