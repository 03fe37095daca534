#include "sph/parallel/essential_size.hpp"

#include <algorithm>

#include "sph/parallel/rank_tree.hpp"

namespace sph::parallel {

EssentialSize essential_size(std::span<const tree::Node> nodes, std::span<const std::uint8_t> marks,
                             std::span<const std::int64_t> offsets, int rank) {
  EssentialSize out;
  if (nodes.empty()) return out;
  const auto first = static_cast<std::uint64_t>(offsets[static_cast<std::size_t>(rank)]);
  const auto last = static_cast<std::uint64_t>(offsets[static_cast<std::size_t>(rank) + 1]);
  out.particles = last - first;
  // Parents come before their children: a node is held if it is the root, its own, in the
  // top, or a child of a node the walks open.
  std::vector<std::uint8_t> held(nodes.size(), 0);
  held[0] = 1;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const tree::Node& nd = nodes[k];
    const bool own = nd.first >= first && nd.last <= last && nd.count() > 0;
    if (own) held[k] = 1;
    if (held[k]) ++out.nodes;
    if (!own && nd.leaf() && (marks[k] & (gravity::probe_summed | gravity::probe_near)))
      out.particles += nd.count();
    const bool open_children =
        spans_ranks(offsets, nd.first, nd.last) || (marks[k] & gravity::probe_opened);
    for (std::uint32_t c = nd.child; c < nd.child + nd.nchild; ++c)
      held[c] = held[c] || open_children;
  }
  return out;
}

std::vector<EssentialSize> essential_sizes(const gravity::TreeWalk& walk,
                                           const gravity::WalkTree& tree,
                                           std::span<const tree::Node> groups,
                                           const gravity::GravityConfig& config, bool relative,
                                           std::span<const std::int64_t> offsets) {
  std::vector<EssentialSize> out;
  for (std::size_t r = 0; r + 1 < offsets.size(); ++r) {
    std::vector<tree::Node> mine;
    for (const tree::Node& g : groups)
      if (static_cast<std::int64_t>(g.last) > offsets[r] &&
          static_cast<std::int64_t>(g.first) < offsets[r + 1])
        mine.push_back(g);
    const std::vector<std::uint8_t> marks =
        gravity::probe_walks(tree, config, relative, walk.probes(mine, {}));
    out.push_back(essential_size(tree.nodes, marks, offsets, static_cast<int>(r)));
  }
  return out;
}

}  // namespace sph::parallel
