#include "sph/tree/octree.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "sph/core/sfc.hpp"

namespace sph::tree {
namespace {

// Octal digit of a 63-bit Morton key at tree level `level` (0 = the root's children).
inline std::uint32_t digit(std::uint64_t key, int level) {
  return static_cast<std::uint32_t>((key >> (3 * (morton_bits - 1 - level))) & 7u);
}

// First index in [lo, hi) whose digit exceeds `o`. A plain binary search, well defined for
// any key order (with sorted keys it is the exact split point).
std::uint32_t split_after(std::span<const std::uint64_t> keys, std::uint32_t lo, std::uint32_t hi,
                          int level, std::uint32_t o) {
  while (lo < hi) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    if (digit(keys[mid], level) <= o)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace

void subdivide(std::vector<Node>& nodes, std::span<const Subdivision> roots,
               std::span<const std::uint64_t> keys, std::uint32_t key_offset,
               std::uint32_t leaf_size) {
  leaf_size = std::max<std::uint32_t>(leaf_size, 1);
  // level[k - start] is the key level at which appended node k splits next.
  const std::size_t start = nodes.size();
  std::vector<int> level;
  level.reserve(nodes.capacity() > start ? nodes.capacity() - start : 0);
  auto split = [&](std::size_t k, int lev) {
    const std::uint32_t first = nodes[k].first - key_offset, last = nodes[k].last - key_offset;
    if (last - first <= leaf_size) return;
    std::array<std::uint32_t, 9> s{};
    std::uint32_t nonempty = 0;
    for (; lev < morton_bits; ++lev) {
      s[0] = first;
      for (std::uint32_t o = 0; o < 8; ++o)
        s[o + 1] = o == 7 ? last : split_after(keys, s[o], last, lev, o);
      nonempty = 0;
      for (std::uint32_t o = 0; o < 8; ++o) nonempty += s[o + 1] > s[o] ? 1u : 0u;
      if (nonempty > 1) break;  // otherwise all in one octant: skip the level
    }
    if (lev >= morton_bits) return;  // identical keys: an oversized leaf
    nodes[k].child = static_cast<std::uint32_t>(nodes.size());
    nodes[k].nchild = nonempty;
    for (std::uint32_t o = 0; o < 8; ++o) {
      if (s[o + 1] == s[o]) continue;
      nodes.push_back(Node{{}, {}, 0.0, s[o] + key_offset, s[o + 1] + key_offset, 0, 0});
      level.push_back(lev + 1);
    }
  };
  for (const Subdivision& r : roots) split(r.node, r.level);
  for (std::size_t k = start; k < nodes.size(); ++k) split(k, level[k - start]);
}

void Octree::build(ConstVec3Span position, std::span<const double> radius, double radius_factor,
                   std::uint32_t leaf_size) {
  build(position, morton_keys(position, bounding_box(position)), radius, radius_factor, leaf_size);
}

void Octree::build(ConstVec3Span position, const std::vector<std::uint64_t>& keys,
                   std::span<const double> radius, double radius_factor, std::uint32_t leaf_size) {
  n_ = position.x.size();
  if (keys.size() != n_)
    throw std::invalid_argument("octree: " + std::to_string(keys.size()) + " keys for " +
                                std::to_string(n_) + " particles");
  if (n_ >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("octree: " + std::to_string(n_) +
                                " particles exceed the 32-bit index range");
  if (!radius.empty() && radius.size() != n_)
    throw std::invalid_argument("octree: " + std::to_string(radius.size()) + " radii for " +
                                std::to_string(n_) + " particles");
  leaf_size_ = std::max<std::uint32_t>(leaf_size, 1);
  nodes_.clear();
  leaves_.clear();
  if (n_ == 0) return;

  sorted_ = std::is_sorted(keys.begin(), keys.end());

  nodes_.reserve(2 * n_ / leaf_size_ + 16);
  nodes_.push_back(Node{{}, {}, 0.0, 0, static_cast<std::uint32_t>(n_), 0, 0});
  const Subdivision root{0, 0};
  subdivide(nodes_, std::span(&root, 1), keys, 0, leaf_size_);
  for (std::size_t k = 0; k < nodes_.size(); ++k)
    if (nodes_[k].leaf()) leaves_.push_back(static_cast<std::uint32_t>(k));
  std::sort(leaves_.begin(), leaves_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return nodes_[a].first < nodes_[b].first; });
  fit_leaves(position, radius, radius_factor, true);
  fit_internal(true);
}

void Octree::refit(ConstVec3Span position, std::span<const double> radius, double radius_factor) {
  if (position.x.size() != n_)
    throw std::invalid_argument("octree refit: particle count changed; rebuild instead");
  fit_leaves(position, radius, radius_factor, true);
  fit_internal(true);
}

void Octree::update_radius(std::span<const double> radius, double radius_factor) {
  if (!radius.empty() && radius.size() != n_)
    throw std::invalid_argument("octree: radius count does not match the particles");
  fit_leaves(ConstVec3Span{}, radius, radius_factor, false);
  fit_internal(false);
}

void Octree::fit_leaves(ConstVec3Span position, std::span<const double> radius, double factor,
                        bool boxes) {
  const auto nl = static_cast<std::int64_t>(leaves_.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t l = 0; l < nl; ++l) {
    fit_leaf(nodes_[leaves_[static_cast<std::size_t>(l)]], position, radius, factor, 0, boxes);
  }
}

void fit_leaf(Node& nd, ConstVec3Span position, std::span<const double> radius, double factor,
              std::uint32_t offset, bool boxes) {
  const std::uint32_t a = nd.first - offset, b = nd.last - offset;
  if (boxes) {
    for (int c = 0; c < 3; ++c) {
      const auto p = position[c];
      double lo = p[a], hi = p[a];
      for (std::uint32_t i = a + 1; i < b; ++i) {
        lo = std::min(lo, p[i]);
        hi = std::max(hi, p[i]);
      }
      nd.lo[c] = lo;
      nd.hi[c] = hi;
    }
  }
  double hm = 0;
  if (!radius.empty())
    for (std::uint32_t i = a; i < b; ++i) hm = std::max(hm, radius[i]);
  nd.h_max = factor * hm;
}

void Octree::fit_internal(bool boxes) {
  for (std::size_t k = nodes_.size(); k-- > 0;)
    if (!nodes_[k].leaf()) fit_to_children(nodes_, k, boxes);
}

void fit_to_children(std::span<Node> nodes, std::size_t k, bool boxes) {
  Node& nd = nodes[k];
  const Node& c0 = nodes[nd.child];
  if (boxes) {
    nd.lo = c0.lo;
    nd.hi = c0.hi;
  }
  nd.h_max = c0.h_max;
  for (std::uint32_t ch = nd.child + 1; ch < nd.child + nd.nchild; ++ch) {
    const Node& cn = nodes[ch];
    if (boxes)
      enclose(nd, cn);
    else
      nd.h_max = std::max(nd.h_max, cn.h_max);
  }
}

std::vector<Node> group_nodes(const Octree& tree, std::uint32_t group_size) {
  return group_nodes(std::span<const Node>(tree.nodes()), group_size);
}

std::vector<Node> group_nodes(std::span<const Node> nodes, std::uint32_t group_size) {
  std::vector<Node> groups;
  if (nodes.empty()) return groups;
  // Groups are whole subtrees of at most group_size particles; small consecutive siblings are
  // merged up to group_size. Octree nodes' occupancy varies eightfold from level to level, so
  // leaves alone make groups of very uneven size; plain Morton chunks would be worse, since the
  // Z curve jumps across cells and a chunk straddling a jump gets a huge box. Merged siblings
  // stay inside their parent's box.
  const std::uint32_t gmax = std::max<std::uint32_t>(group_size, 1);
  auto emit = [&](std::uint32_t a, std::uint32_t b) {  // children a..b-1, consecutive
    Node g = nodes[a];
    g.last = nodes[b - 1].last;
    g.child = g.nchild = 0;
    for (std::uint32_t k = a + 1; k < b; ++k) enclose(g, nodes[k]);
    groups.push_back(g);
  };
  std::vector<std::uint32_t> stack{0};
  if (nodes[0].count() <= gmax || nodes[0].leaf()) {
    emit(0, 1);
    return groups;
  }
  while (!stack.empty()) {
    const Node& nd = nodes[stack.back()];
    stack.pop_back();
    // Children in order: runs of consecutive small ones become groups, big ones are split.
    std::uint32_t run_start = nd.child, run_count = 0;
    std::vector<std::uint32_t> big;
    for (std::uint32_t ch = nd.child; ch < nd.child + nd.nchild; ++ch) {
      const Node& cn = nodes[ch];
      const bool small = cn.count() <= gmax || cn.leaf();
      if (!small || run_count + cn.count() > gmax) {
        if (run_count > 0) emit(run_start, ch);
        run_count = 0;
        run_start = ch;
      }
      if (small) {
        if (run_count == 0) run_start = ch;
        run_count += cn.count();
      } else {
        big.push_back(ch);
        run_start = ch + 1;
      }
    }
    if (run_count > 0) emit(run_start, nd.child + nd.nchild);
    for (auto it = big.rbegin(); it != big.rend(); ++it) stack.push_back(*it);
  }
  // Groups are not found in particle order; sort them.
  std::sort(groups.begin(), groups.end(),
            [](const Node& a, const Node& b) { return a.first < b.first; });
  return groups;
}

std::vector<Node> split_mixed_groups(std::vector<Node> groups, ConstVec3Span position,
                                     std::span<const double> radius, double factor, double ratio) {
  if (radius.empty() || !(ratio > 1)) return groups;
  std::vector<Node> out;
  out.reserve(groups.size());
  // Range [a, b): emit it as one piece if its radii are within the ratio, else its halves.
  auto split = [&](auto&& self, std::uint32_t a, std::uint32_t b) -> void {
    Node piece{};
    piece.first = a;
    piece.last = b;
    piece.lo = {position.x[a], position.y[a], position.z[a]};
    piece.hi = piece.lo;
    double h_min = factor * radius[a];
    piece.h_max = h_min;
    for (std::uint32_t i = a + 1; i < b; ++i) {
      const std::array<double, 3> xi{position.x[i], position.y[i], position.z[i]};
      for (int c = 0; c < 3; ++c) {
        piece.lo[c] = std::min(piece.lo[c], xi[c]);
        piece.hi[c] = std::max(piece.hi[c], xi[c]);
      }
      const double H = factor * radius[i];
      h_min = std::min(h_min, H);
      piece.h_max = std::max(piece.h_max, H);
    }
    if (b - a == 1 || piece.h_max <= ratio * h_min) {
      out.push_back(piece);
      return;
    }
    const std::uint32_t mid = a + (b - a) / 2;
    self(self, a, mid);
    self(self, mid, b);
  };
  for (const Node& g : groups) {
    double h_min = g.h_max;
    for (std::uint32_t i = g.first; i < g.last; ++i) h_min = std::min(h_min, factor * radius[i]);
    if (g.h_max <= ratio * h_min) {
      out.push_back(g);  // the common case: the subtree's own box
    } else {
      split(split, g.first, g.last);
    }
  }
  return out;
}

void refresh_group_radius(std::vector<Node>& groups, std::span<const double> radius,
                          double factor) {
  for (Node& g : groups) {
    double h = 0;
    for (std::uint32_t i = g.first; i < g.last; ++i) h = std::max(h, factor * radius[i]);
    g.h_max = h;
  }
}

}  // namespace sph::tree
