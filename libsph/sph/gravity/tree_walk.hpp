#pragma once
// The tree code's stages (gravity.hpp: the opening criteria, the near and far lists, the
// grad-h terms) over a tree and sink groups that the caller gives: compute_gravity's tree
// mode gives the step's octree; over MPI ranks parallel/distributed_gravity gives the serial
// tree built collectively, with the leaves a rank's walk opens fetched from their owners and
// renumbered into its particle arrays. Given the same nodes, moments, groups and particles,
// every stage does the same arithmetic in the same order, so a sink's result is the serial
// run's bit for bit wherever it is computed.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/gravity/moments.hpp"
#include "sph/tree/octree.hpp"

namespace sph::gravity {

namespace detail {
struct Inputs;
struct Supports;
}  // namespace detail

/// A tree to walk: nodes as tree::Octree's (children after parents) with h_max the largest
/// reach (TreeWalk::reach) below them; a leaf's range indexes the walk's particle arrays (only
/// the leaves a walk opens need valid ranges); and every node's moments.
struct WalkTree {
  std::span<const tree::Node> nodes;
  const Moments* moments = nullptr;
};

/// A box standing for the sink groups inside it: its walk opens every node their walks open,
/// because each opening criterion is monotone (the box is nearer every node than any group in
/// it, its largest reach and its smallest old acceleration bound theirs). Over MPI ranks each
/// rank sends probes for clusters of its groups, and each owner walks them over its part of
/// the tree to find what of it the groups' walks need.
struct Probe {
  tree::Node box;         ///< tight box; h_max the largest reach (TreeWalk::reach)
  double relative_limit;  ///< alpha times the smallest old acceleration (0 without)
  double zeta_reach;      ///< largest softening support, with the grad-h terms (else 0)
  bool active;            ///< holds an active sink (else only the zeta pass reads sources)
};

/// probe_walks' marks per node: opened (an internal node whose children the walks test),
/// summed (a leaf whose particles the walks sum), near (a leaf whose particles' z the sums or
/// the zeta pass read).
inline constexpr std::uint8_t probe_opened = 1, probe_summed = 2, probe_near = 4;

/// What the walks of `probes` do with each node of `tree` (marks as above, or 0 if untouched);
/// `relative`: the relative opening criterion is on (the walks have old accelerations). With
/// `touched`, also per probe whether its walk marks a node flagged in `watched`.
std::vector<std::uint8_t> probe_walks(const WalkTree& tree, const GravityConfig& config,
                                      bool relative, std::span<const Probe> probes,
                                      std::span<const std::uint8_t> watched = {},
                                      std::vector<std::uint8_t>* touched = nullptr);

class TreeWalk {
 public:
  /// The particles (sinks and sources alike) and the solver; checks them as compute_gravity
  /// does (InputError). The spans must outlive the walk.
  TreeWalk(ConstVec3Span position, std::span<const double> mass, std::span<const double> h,
           const GravityConfig& config, ConstVec3Span previous_acc = {},
           const GradHTerms& grad_h = {});
  ~TreeWalk();
  TreeWalk(const TreeWalk&) = delete;
  TreeWalk& operator=(const TreeWalk&) = delete;

  /// Each particle's reach: its softening support, or with the grad-h terms the larger of it
  /// and the density kernel's (the tree's radii, factor 1).
  std::span<const double> reach() const;
  /// The sink groups from a tree's groups (tree::group_nodes): those of mixed supports split
  /// (tree::split_mixed_groups, config.group_split_ratio).
  std::vector<tree::Node> split_groups(std::vector<tree::Node> groups) const;
  /// Probes for `clusters` (ranges of consecutive sink groups of this walk's particles), for
  /// the owners of the tree's other parts to list what the groups' walks need.
  std::vector<Probe> probes(std::span<const tree::Node> clusters,
                            std::span<const std::uint8_t> active) const;
  bool grad_h() const;
  /// The grad-h terms' z = zeta / Omega of every particle of `groups` (nothing without the
  /// terms); returns the seconds it took.
  double zeta(const WalkTree& tree, std::span<const tree::Node> groups);
  /// z per particle, writable (a caller fills in what others computed).
  std::span<double> zeta_over_omega();
  /// Acceleration and specific potential of the particles of `groups` marked in `active`
  /// (empty: all); the others' entries are left as they are. potential_energy sums those
  /// sinks (exactly).
  GravityResult walk(const WalkTree& tree, std::span<const tree::Node> groups,
                     std::span<const std::uint8_t> active, Vec3Span acc_out,
                     std::span<double> potential_out) const;

  /// The per-particle inputs of the other solvers (internal).
  detail::Inputs inputs(std::span<const std::uint8_t> active) const;

 private:
  ConstVec3Span position_;
  std::span<const double> mass_;
  GravityConfig config_;
  ConstVec3Span previous_acc_;
  GradHTerms grad_h_;
  std::unique_ptr<detail::Supports> supports_;
};

}  // namespace sph::gravity
