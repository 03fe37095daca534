#pragma once
// The pieces of a rank's subtrees that it sends to another rank for that rank's gravity
// walks, and their reception: together with the top of the tree (rank_tree.hpp) they make the
// receiver's locally essential tree. A piece is a local root's subtree cut where the
// receiver's walks stop: every child of a node they open, with its box, largest support and
// moments, and the particles of the leaves they open (gravity::probe_walks's marks); a node
// they test but do not open arrives pruned (tree::Node::pruned).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "sph/parallel/rank_tree.hpp"

namespace sph::parallel {

/// Appends the piece of own local root `root`'s subtree that `marks` (gravity::probe_walks's,
/// per node of t; empty: the whole subtree) ask for to `out`: its nodes breadth first, then
/// for each leaf with particles their `columns` (this rank's particles; values of one column
/// after another). The leaves marked near are appended to `near` in the order sent.
void pack_subtree(const RankTree& t, std::uint32_t root, std::span<const std::uint8_t> marks,
                  std::span<const std::span<const double>> columns, std::vector<std::byte>& out,
                  std::vector<std::uint32_t>& near);

/// Reads pieces written by pack_subtree (of `columns` columns) into t: each root gets its
/// children, the other nodes are appended (with their moments); each leaf with particles goes
/// to take(node, values), the near ones are appended to `near` in the order received.
void unpack_subtrees(RankTree& t, std::span<const std::byte> in, std::size_t columns,
                     const std::function<void(std::uint32_t, std::vector<double>)>& take,
                     std::vector<std::uint32_t>& near);

}  // namespace sph::parallel
