#pragma once
// Neighbour search for the SPH loops: a group walk over the octree (octree.hpp). Each leaf of
// at most `leaf_size` Morton-consecutive particles is a group; for it the walk collects every
// particle j that may be a neighbour of some i in the group, and hands the list to the
// physics, which does the exact distance test in a tight, vectorisable inner loop. Walking once
// per group rather than per particle is what GADGET-2 and SWIFT's cell pairs do; it trades a
// few extra candidates (efficiency = true pairs / candidates, see bench_neighbours) for far less
// tree traversal.
//
// Modes (support radius H_i = support_factor * h_i, e.g. gamma_K h in SWIFT's convention):
//   gather:    j is a candidate if it may satisfy |r_ij| < H_i      for some i in the group;
//   symmetric: j is a candidate if it may satisfy |r_ij| < max(H_i, H_j).
// Candidate lists are exact supersets: every j with |r_ij| < H (per mode) for some i of the
// group is in the list (the group itself included, so i is its own candidate). They hold each j
// once, in ascending (Morton) order. With periodic axes the caller takes minimum-image
// separations (Boundary::min_image); build() requires H < L/2 and says which particle fails.
#include <array>
#include <atomic>
#include <cstdint>
#include <exception>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/tree/boundary.hpp"
#include "sph/tree/octree.hpp"

namespace sph::tree {

enum class NeighbourMode { gather, symmetric };

class NeighbourSearch {
 public:
  /// `leaf_size`: most particles in a tree leaf. `group_size`: particles per walk group, as
  /// consecutive Morton chunks; 0 makes every leaf a group. `split_ratio`: a group whose
  /// largest H exceeds this times its smallest is split (tree::split_mixed_groups); 0: never.
  explicit NeighbourSearch(Boundary boundary = Boundary::open(), std::uint32_t leaf_size = 16,
                           std::uint32_t group_size = 32, double split_ratio = default_split_ratio)
      : boundary_(boundary),
        leaf_size_(leaf_size),
        group_size_(group_size),
        split_ratio_(split_ratio) {}

  /// Build the tree over `position` (sorted with sph::sort_by_morton for efficiency) with
  /// support radii H_i = support_factor * h[i]. The spans are kept, not copied: they must stay
  /// valid and unchanged (or be re-announced with refit/update_support) while walking.
  /// Throws InputError if a periodic axis has a particle outside the box or H >= L/2.
  void build(ConstVec3Span position, std::span<const double> h, double support_factor = 1.0);
  /// Walk `tree` instead of a tree of its own: the caller builds it over the positions it
  /// then passes to build(), with this search's leaf size, and build() only refreshes its
  /// support radii (the step recipe shares one tree between the SPH loops and gravity).
  /// nullptr: build a tree of its own again.
  void share_tree(Octree* tree) { shared_ = tree; }
  /// Positions moved (and maybe h changed) but particles were not re-sorted: keep the
  /// topology, refit boxes. Exact; cheaper than build().
  void refit(ConstVec3Span position, std::span<const double> h, double support_factor = 1.0);
  /// Only h changed (e.g. during the smoothing-length iteration). The groups stay as they
  /// are (their h_max refreshed), so group indices stay valid across the iteration.
  void update_support(std::span<const double> h, double support_factor = 1.0);

  /// Call f(group_first, group_last, candidates) for every group [group_first, group_last),
  /// from OpenMP threads (dynamic schedule). `candidates` is valid only during the call. f
  /// must be safe to call concurrently for different groups (writes to i in the group only).
  /// An exception thrown by f stops the walk and is rethrown here.
  template <class F>
  void for_each_group(NeighbourMode mode, F&& f) const;

  /// The candidate list of group g (0..group_count()-1), into `out`.
  void candidates(std::size_t g, NeighbourMode mode, std::vector<std::uint32_t>& out,
                  std::vector<std::uint32_t>& stack) const;

  /// Every particle j with |x_j - point| < radius (minimum image if periodic), ascending.
  std::vector<std::uint32_t> neighbours_of(std::array<double, 3> point, double radius) const;

  std::size_t group_count() const { return groups_.size(); }
  /// Group g: particle range and tight box (the h_max field holds the largest H).
  const Node& group(std::size_t g) const { return groups_[g]; }
  const Octree& tree() const { return shared_ ? *shared_ : own_tree_; }
  std::uint32_t leaf_size() const { return leaf_size_; }
  const Boundary& boundary() const { return boundary_; }
  double support(std::size_t i) const { return factor_ * h_[i]; }
  /// Bytes the search holds: its groups and its own tree (a shared tree is its owner's).
  std::size_t bytes() const {
    return groups_.capacity() * sizeof(Node) + (shared_ ? 0 : own_tree_.bytes());
  }

 private:
  void check_periodic() const;

  Boundary boundary_;
  void make_groups();

  std::uint32_t leaf_size_;
  std::uint32_t group_size_;
  double split_ratio_;
  std::vector<Node> groups_;
  Octree& mutable_tree() { return shared_ ? *shared_ : own_tree_; }
  Octree own_tree_;
  Octree* shared_ = nullptr;
  ConstVec3Span pos_{};
  std::span<const double> h_{};
  double factor_ = 1.0;
};

/// The O(N^2) twin (OpenMP over i): for every i the sorted list of j (i included) with
/// |r_ij| < H_i (gather) or < max(H_i, H_j) (symmetric), minimum image if periodic.
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(ConstVec3Span position,
                                                               std::span<const double> h,
                                                               double support_factor,
                                                               NeighbourMode mode,
                                                               const Boundary& boundary);

// ---- implementation of the template -------------------------------------------------------

template <class F>
void NeighbourSearch::for_each_group(NeighbourMode mode, F&& f) const {
  const auto ng = static_cast<std::int64_t>(groups_.size());
  std::exception_ptr error;
  std::atomic<bool> failed{false};
#pragma omp parallel
  {
    std::vector<std::uint32_t> cand, stack;
    cand.reserve(2048);
    stack.reserve(256);
#pragma omp for schedule(dynamic, 8)
    for (std::int64_t g = 0; g < ng; ++g) {
      if (failed.load(std::memory_order_relaxed)) continue;
      try {
        candidates(static_cast<std::size_t>(g), mode, cand, stack);
        const Node& grp = groups_[static_cast<std::size_t>(g)];
        f(grp.first, grp.last, std::span<const std::uint32_t>(cand));
      } catch (...) {
#pragma omp critical(sph_tree_walk_error)
        {
          if (!error) error = std::current_exception();
        }
        failed.store(true, std::memory_order_relaxed);
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace sph::tree
