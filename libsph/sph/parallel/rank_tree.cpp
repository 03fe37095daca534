#include "sph/parallel/rank_tree.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "sph/core/sfc.hpp"

namespace sph::parallel {
namespace {

// Octal digit of a key at tree level `level` (0 = the root's children), as tree::Octree.
inline std::uint32_t digit(std::uint64_t key, int level) {
  return static_cast<std::uint32_t>((key >> (3 * (morton_bits - 1 - level))) & 7u);
}

// A local root's box, largest support and moments, as sent to every rank.
constexpr std::size_t root_values = 7 + 10;
constexpr std::size_t root_record = sizeof(std::uint64_t) + root_values * sizeof(double);

void pack_root(const RankTree& t, std::size_t k, std::vector<std::byte>& out) {
  const tree::Node& nd = t.nodes[k];
  const gravity::Moments& mo = t.moments;
  const std::array<double, root_values> v{
      nd.lo[0], nd.lo[1], nd.lo[2],  nd.hi[0],  nd.hi[1],  nd.hi[2],  nd.h_max,  mo.m[k],  mo.cx[k],
      mo.cy[k], mo.cz[k], mo.qxx[k], mo.qxy[k], mo.qxz[k], mo.qyy[k], mo.qyz[k], mo.qzz[k]};
  const std::uint64_t index = k;
  const std::size_t at = out.size();
  out.resize(at + root_record);
  std::memcpy(out.data() + at, &index, sizeof index);
  std::memcpy(out.data() + at + sizeof index, v.data(), sizeof v);
}

void unpack_root(RankTree& t, const std::byte* at) {
  std::uint64_t k = 0;
  std::array<double, root_values> v{};
  std::memcpy(&k, at, sizeof k);
  std::memcpy(v.data(), at + sizeof k, sizeof v);
  if (k >= t.top_count || t.top_owner[k] < 0)
    throw std::runtime_error("rank tree: a local root record for a node that is none");
  tree::Node& nd = t.nodes[k];
  nd.lo = {v[0], v[1], v[2]};
  nd.hi = {v[3], v[4], v[5]};
  nd.h_max = v[6];
  nd.child = tree::Node::pruned_child;  // its subtree is its owner's
  nd.nchild = 0;
  gravity::Moments& mo = t.moments;
  mo.m[k] = v[7], mo.cx[k] = v[8], mo.cy[k] = v[9], mo.cz[k] = v[10];
  mo.qxx[k] = v[11], mo.qxy[k] = v[12], mo.qxz[k] = v[13];
  mo.qyy[k] = v[14], mo.qyz[k] = v[15], mo.qzz[k] = v[16];
}

}  // namespace

int rank_holding(std::span<const std::int64_t> offsets, std::uint64_t j) {
  const auto it = std::upper_bound(offsets.begin(), offsets.end(), static_cast<std::int64_t>(j));
  return static_cast<int>(it - offsets.begin()) - 1;
}

bool spans_ranks(std::span<const std::int64_t> offsets, std::uint64_t first, std::uint64_t last) {
  const auto r = static_cast<std::size_t>(rank_holding(offsets, first));
  return r + 1 < offsets.size() && static_cast<std::int64_t>(last) > offsets[r + 1];
}

int RankTree::owner_of(std::uint64_t j) const {
  return rank_holding(offsets, j);
}

std::vector<std::uint32_t> RankTree::own_leaves() const {
  std::vector<std::uint32_t> out;
  for (std::size_t k = 0; k < own_end; ++k)
    if (owns(k) && nodes[k].leaf()) out.push_back(static_cast<std::uint32_t>(k));
  std::sort(out.begin(), out.end(),
            [&](std::uint32_t a, std::uint32_t b) { return nodes[a].first < nodes[b].first; });
  return out;
}

RankTree build_rank_tree(std::span<const std::uint64_t> keys, ConstVec3Span position,
                         std::span<const double> mass, std::span<const double> radius,
                         double radius_factor, std::uint32_t leaf_size, const Communicator& comm) {
  RankTree t;
  t.rank = comm.rank();
  const std::size_t n_local = keys.size();
  t.offsets = comm.gather_all(std::vector<std::int64_t>{static_cast<std::int64_t>(n_local)});
  t.offsets.insert(t.offsets.begin(), 0);
  for (std::size_t r = 1; r < t.offsets.size(); ++r) t.offsets[r] += t.offsets[r - 1];
  const auto total = static_cast<std::size_t>(t.offsets.back());
  if (total >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("rank tree: beyond the 32-bit index range");
  if (total == 0) return t;
  leaf_size = std::max<std::uint32_t>(leaf_size, 1);
  const std::size_t lo = t.first_local(), hi = lo + n_local;
  // The rank holding all of [first, last), or -1.
  auto holder = [&](std::uint32_t first, std::uint32_t last) {
    return spans_ranks(t.offsets, first, last) ? -1 : t.owner_of(first);
  };
  auto append = [&](std::uint32_t first, std::uint32_t last) {
    t.nodes.push_back(tree::Node{{}, {}, 0.0, first, last, 0, 0});
    t.top_owner.push_back(holder(first, last));
  };

  // The top, breadth first as tree::Octree::build, one generation at a time: the octant
  // counts of each shared node of the generation at its level are summed over the ranks; one
  // with a single occupied octant tries the next level in the next round (the serial loop's
  // skipped levels); then the children are appended in the generation's order.
  std::vector<tree::Subdivision> mine, generation;
  append(0, static_cast<std::uint32_t>(total));
  auto classify = [&](std::uint32_t k, int level) {
    const tree::Node& nd = t.nodes[k];
    const bool splits = nd.count() > leaf_size && level < morton_bits;
    if (t.top_owner[k] < 0) {
      if (!splits) throw std::logic_error("rank tree: a leaf spans two ranks");
      generation.push_back({k, level});
    } else if (t.top_owner[k] == t.rank && splits) {
      mine.push_back({k, level});
    }
  };
  classify(0, 0);
  while (!generation.empty()) {
    std::vector<std::array<std::int64_t, 8>> split(generation.size());
    std::vector<std::uint8_t> resolved(generation.size(), 0);
    for (;;) {
      std::vector<std::size_t> open;
      for (std::size_t g = 0; g < generation.size(); ++g)
        if (!resolved[g]) open.push_back(g);
      if (open.empty()) break;
      std::vector<std::int64_t> octants(8 * open.size(), 0);
      for (std::size_t k = 0; k < open.size(); ++k) {
        const tree::Subdivision& p = generation[open[k]];
        const tree::Node& nd = t.nodes[p.node];
        const std::size_t a = std::clamp<std::size_t>(nd.first, lo, hi) - lo;
        const std::size_t b = std::clamp<std::size_t>(nd.last, lo, hi) - lo;
        // The local part is sorted: each octant's end by binary search.
        std::size_t from = a;
        for (std::uint32_t o = 0; o < 8; ++o) {
          const auto end =
              std::partition_point(keys.begin() + static_cast<std::ptrdiff_t>(from),
                                   keys.begin() + static_cast<std::ptrdiff_t>(b),
                                   [&](std::uint64_t key) { return digit(key, p.level) <= o; });
          const auto to = static_cast<std::size_t>(end - keys.begin());
          octants[8 * k + o] = static_cast<std::int64_t>(to - from);
          from = to;
        }
      }
      comm.sum(octants);
      for (std::size_t k = 0; k < open.size(); ++k) {
        tree::Subdivision& p = generation[open[k]];
        int occupied = 0;
        for (int o = 0; o < 8; ++o) occupied += octants[8 * k + static_cast<std::size_t>(o)] > 0;
        if (occupied > 1) {
          resolved[open[k]] = 1;
          std::copy_n(octants.begin() + static_cast<std::ptrdiff_t>(8 * k), 8,
                      split[open[k]].begin());
        } else if (p.level + 1 >= morton_bits) {
          throw std::logic_error("rank tree: a leaf of identical keys spans two ranks");
        } else {
          ++p.level;
        }
      }
    }
    const std::vector<tree::Subdivision> splitting = std::move(generation);
    generation.clear();
    for (std::size_t g = 0; g < splitting.size(); ++g) {
      int occupied = 0;
      for (std::int64_t c : split[g]) occupied += c > 0;
      {
        tree::Node& nd = t.nodes[splitting[g].node];  // (before the array grows)
        nd.child = static_cast<std::uint32_t>(t.nodes.size());
        nd.nchild = static_cast<std::uint32_t>(occupied);
      }
      std::uint32_t at = t.nodes[splitting[g].node].first;
      for (std::int64_t c64 : split[g]) {
        const auto c = static_cast<std::uint32_t>(c64);
        if (c == 0) continue;
        append(at, at + c);
        classify(static_cast<std::uint32_t>(t.nodes.size() - 1), splitting[g].level + 1);
        at += c;
      }
    }
  }
  t.top_count = t.nodes.size();

  // This rank's subtrees, with the serial subdivision.
  tree::subdivide(t.nodes, mine, keys, static_cast<std::uint32_t>(lo), leaf_size);
  t.own_end = t.nodes.size();
  t.moments.resize(t.nodes.size());

  // Its leaves from its particles, its internal nodes from their children (the subtrees
  // below the local roots first: children come after parents).
  for (const std::uint32_t k : t.own_leaves()) {
    tree::Node& nd = t.nodes[k];
    tree::fit_leaf(nd, position, radius, radius_factor, static_cast<std::uint32_t>(lo));
    tree::Node local = nd;
    local.first -= static_cast<std::uint32_t>(lo);
    local.last -= static_cast<std::uint32_t>(lo);
    gravity::leaf_moments(local, k, position, mass, t.moments);
  }
  auto fit = [&](std::size_t k) {
    tree::fit_to_children(t.nodes, k);
    gravity::internal_moment(t.nodes, k, t.moments);
  };
  for (std::size_t k = t.own_end; k-- > t.top_count;)
    if (!t.nodes[k].leaf()) fit(k);
  std::vector<std::byte> roots;
  for (std::size_t k = 0; k < t.top_count; ++k) {
    if (t.top_owner[k] != t.rank) continue;
    if (!t.nodes[k].leaf()) fit(k);
    pack_root(t, k, roots);
  }

  // Every rank's local roots to every rank; then the shared nodes from their children.
  const std::vector<std::vector<std::byte>> send(static_cast<std::size_t>(comm.size()), roots);
  const auto got = comm.exchange(send);
  for (std::size_t r = 0; r < got.size(); ++r) {
    if (static_cast<int>(r) == t.rank) continue;
    if (got[r].size() % root_record != 0) throw std::runtime_error("rank tree: a cut message");
    for (std::size_t at = 0; at < got[r].size(); at += root_record)
      unpack_root(t, got[r].data() + at);
  }
  for (std::size_t k = t.top_count; k-- > 0;)
    if (t.top_owner[k] < 0) fit(k);
  return t;
}

}  // namespace sph::parallel
