#include "sph/parallel/essential_tree.hpp"

#include <array>
#include <cstring>
#include <stdexcept>

#include "sph/gravity/tree_walk.hpp"

namespace sph::parallel {
namespace {

constexpr std::uint32_t has_children = 1, has_particles = 2, is_near = 4;

// One node as sent: box and largest support, moments, global range, what follows.
struct Record {
  std::array<double, 7> box;
  std::array<double, 10> moments;
  std::uint32_t first, last, flags, nchild;
};

Record record_of(const RankTree& t, std::uint32_t k, std::uint32_t flags) {
  const tree::Node& nd = t.nodes[k];
  const gravity::Moments& mo = t.moments;
  return Record{{nd.lo[0], nd.lo[1], nd.lo[2], nd.hi[0], nd.hi[1], nd.hi[2], nd.h_max},
                {mo.m[k], mo.cx[k], mo.cy[k], mo.cz[k], mo.qxx[k], mo.qxy[k], mo.qxz[k], mo.qyy[k],
                 mo.qyz[k], mo.qzz[k]},
                nd.first,
                nd.last,
                flags,
                flags & has_children ? nd.nchild : 0};
}

template <class T>
void put(std::vector<std::byte>& out, const T& v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof v);
  std::memcpy(out.data() + at, &v, sizeof v);
}

template <class T>
T get(std::span<const std::byte> in, std::size_t& at) {
  T v;
  if (at + sizeof v > in.size()) throw std::runtime_error("essential tree: a cut message");
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

void push_moments(gravity::Moments& mo, const std::array<double, 10>& v) {
  mo.m.push_back(v[0]), mo.cx.push_back(v[1]), mo.cy.push_back(v[2]), mo.cz.push_back(v[3]);
  mo.qxx.push_back(v[4]), mo.qxy.push_back(v[5]), mo.qxz.push_back(v[6]);
  mo.qyy.push_back(v[7]), mo.qyz.push_back(v[8]), mo.qzz.push_back(v[9]);
}

}  // namespace

void pack_subtree(const RankTree& t, std::uint32_t root, std::span<const std::uint8_t> marks,
                  std::span<const std::span<const double>> columns, std::vector<std::byte>& out,
                  std::vector<std::uint32_t>& near) {
  if (!t.owns(root) || root >= t.top_count)
    throw std::logic_error("essential tree: a piece of a subtree this rank does not own");
  auto flags_of = [&](std::uint32_t k) {
    const tree::Node& nd = t.nodes[k];
    const std::uint8_t m = marks.empty()
                               ? gravity::probe_opened | gravity::probe_summed | gravity::probe_near
                               : marks[k];
    if (!nd.leaf()) return m & gravity::probe_opened ? has_children : 0u;
    std::uint32_t f = 0;
    if (m & (gravity::probe_summed | gravity::probe_near)) f |= has_particles;
    if (m & gravity::probe_near) f |= is_near;
    return f;
  };
  // Breadth first: the root, then the children of each opened node in the order reached.
  std::vector<std::uint32_t> order{root};
  std::vector<Record> records{record_of(t, root, flags_of(root))};
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (!(records[i].flags & has_children)) continue;
    const tree::Node& nd = t.nodes[order[i]];
    for (std::uint32_t c = nd.child; c < nd.child + nd.nchild; ++c) {
      order.push_back(c);
      records.push_back(record_of(t, c, flags_of(c)));
    }
  }
  put(out, static_cast<std::uint64_t>(root));
  put(out, static_cast<std::uint64_t>(records.size()));
  for (const Record& r : records) put(out, r);
  const std::size_t lo = t.first_local();
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!(records[i].flags & has_particles)) continue;
    const std::size_t a = records[i].first - lo, b = records[i].last - lo;
    for (const auto& col : columns) {
      const std::size_t at = out.size();
      out.resize(at + (b - a) * sizeof(double));
      std::memcpy(out.data() + at, col.data() + a, (b - a) * sizeof(double));
    }
    if (records[i].flags & is_near) near.push_back(order[i]);
  }
}

void unpack_subtrees(RankTree& t, std::span<const std::byte> in, std::size_t columns,
                     const std::function<void(std::uint32_t, std::vector<double>)>& take,
                     std::vector<std::uint32_t>& near) {
  std::size_t at = 0;
  while (at < in.size()) {
    const auto root = get<std::uint64_t>(in, at);
    const auto count = get<std::uint64_t>(in, at);
    if (root >= t.top_count || t.top_owner[root] < 0 || t.top_owner[root] == t.rank ||
        !t.nodes[root].pruned() || count == 0 || count > in.size())
      throw std::runtime_error("essential tree: a piece for a node that cannot take one");
    std::vector<Record> records(count);
    for (Record& r : records) r = get<Record>(in, at);
    // Record i's node: the root, then appended in order (children stay contiguous).
    std::vector<std::uint32_t> index(count);
    index[0] = static_cast<std::uint32_t>(root);
    std::size_t next = 1;  // the next record not yet placed as someone's child
    const std::size_t base = t.nodes.size();
    for (std::size_t i = 1; i < count; ++i) index[i] = static_cast<std::uint32_t>(base + i - 1);
    for (std::size_t i = 0; i < count; ++i) {
      const Record& r = records[i];
      tree::Node nd{{r.box[0], r.box[1], r.box[2]},
                    {r.box[3], r.box[4], r.box[5]},
                    r.box[6],
                    r.first,
                    r.last,
                    tree::Node::pruned_child,
                    0};
      if (r.flags & has_children) {
        if (r.nchild == 0 || next + r.nchild > count)
          throw std::runtime_error("essential tree: a piece with missing children");
        nd.child = index[next];
        nd.nchild = r.nchild;
        next += r.nchild;
      } else if (r.flags & has_particles) {
        nd.child = 0;
      }
      if (i == 0) {
        t.nodes[root] = nd;
      } else {
        t.nodes.push_back(nd);
        push_moments(t.moments, r.moments);
      }
    }
    if (next != count) throw std::runtime_error("essential tree: a piece with stray nodes");
    for (std::size_t i = 0; i < count; ++i) {
      const Record& r = records[i];
      if (!(r.flags & has_particles)) continue;
      const std::size_t n = columns * (r.last - r.first);
      if (at + n * sizeof(double) > in.size())
        throw std::runtime_error("essential tree: a cut message");
      std::vector<double> v(n);
      if (n > 0) std::memcpy(v.data(), in.data() + at, n * sizeof(double));
      at += n * sizeof(double);
      take(index[i], std::move(v));
      if (r.flags & is_near) near.push_back(index[i]);
    }
  }
}

}  // namespace sph::parallel
