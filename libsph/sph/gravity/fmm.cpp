#include "sph/gravity/fmm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sph/gravity/expansion.hpp"

namespace sph::gravity::fmm {
namespace {

struct CellPair {
  std::uint32_t a, b;
};

// Centres of mass, radii, the cells' roles and the walk's pairs (what does not depend on the
// order). The fmm's leaves are the tree nodes of at most `leaf_size` particles (or the tree's
// leaves): the nodes below them take no part.
struct Cells {
  enum Role : std::uint8_t { internal, leaf, below };
  std::vector<double> m, cx, cy, cz, b;
  std::vector<double> a_min;  ///< smallest previous |a| in the cell (the adaptive criterion)
  std::vector<std::uint8_t> role;
  std::vector<std::uint32_t> leaves;  ///< the leaf cells, in particle order
  std::vector<std::int64_t> slot;     ///< position of a leaf cell in `leaves`, or -1
  // The walk's pairs, per independent call of the walk, in walk order.
  std::vector<std::vector<CellPair>> m2l, p2p;
  bool is_leaf(std::uint32_t k) const { return role[k] == leaf; }
};

void assign_roles(const tree::Octree& t, std::uint32_t leaf_size, Cells& c) {
  const auto& nodes = t.nodes();
  c.role.assign(nodes.size(), Cells::below);
  c.slot.assign(nodes.size(), -1);
  c.leaves.clear();
  if (nodes.empty()) return;
  auto role_of = [&](const tree::Node& nd) {
    return nd.leaf() || nd.count() <= leaf_size ? Cells::leaf : Cells::internal;
  };
  c.role[0] = role_of(nodes[0]);
  for (std::size_t k = 0; k < nodes.size(); ++k) {  // parents come before their children
    if (c.role[k] != Cells::internal) continue;
    const tree::Node& nd = nodes[k];
    for (std::uint32_t ch = nd.child; ch < nd.child + nd.nchild; ++ch)
      c.role[ch] = role_of(nodes[ch]);
  }
  // Leaf cells in particle order: by their first particle.
  for (std::size_t k = 0; k < nodes.size(); ++k)
    if (c.role[k] == Cells::leaf) c.leaves.push_back(static_cast<std::uint32_t>(k));
  std::sort(c.leaves.begin(), c.leaves.end(),
            [&](std::uint32_t a, std::uint32_t b) { return nodes[a].first < nodes[b].first; });
  for (std::size_t l = 0; l < c.leaves.size(); ++l)
    c.slot[c.leaves[l]] = static_cast<std::int64_t>(l);
}

void centres(const tree::Octree& t, ConstVec3Span x, std::span<const double> mass, Cells& c) {
  const auto& nodes = t.nodes();
  const std::size_t nn = nodes.size();
  for (auto* v : {&c.m, &c.cx, &c.cy, &c.cz, &c.b}) v->assign(nn, 0.0);
  auto place = [&](std::size_t k, double M, double sx, double sy, double sz) {
    const tree::Node& nd = nodes[k];
    // Massless cells sit at their box centre (they contribute nothing).
    c.m[k] = M;
    c.cx[k] = M > 0 ? sx / M : 0.5 * (nd.lo[0] + nd.hi[0]);
    c.cy[k] = M > 0 ? sy / M : 0.5 * (nd.lo[1] + nd.hi[1]);
    c.cz[k] = M > 0 ? sz / M : 0.5 * (nd.lo[2] + nd.hi[2]);
    // The farthest corner of the tight box bounds the particles' distance from the centre.
    const double ctr[3] = {c.cx[k], c.cy[k], c.cz[k]};
    double b2 = 0;
    for (int d = 0; d < 3; ++d) {
      const double e = std::max(ctr[d] - nd.lo[d], nd.hi[d] - ctr[d]);
      b2 += e * e;
    }
    c.b[k] = std::sqrt(b2);
  };
  for (std::size_t k = nn; k-- > 0;) {
    const tree::Node& nd = nodes[k];
    double M = 0, sx = 0, sy = 0, sz = 0;
    if (nd.leaf()) {
      for (std::uint32_t i = nd.first; i < nd.last; ++i) {
        M += mass[i];
        sx += mass[i] * x.x[i];
        sy += mass[i] * x.y[i];
        sz += mass[i] * x.z[i];
      }
    } else {
      for (std::uint32_t ch = nd.child; ch < nd.child + nd.nchild; ++ch) {
        M += c.m[ch];
        sx += c.m[ch] * c.cx[ch];
        sy += c.m[ch] * c.cy[ch];
        sz += c.m[ch] * c.cz[ch];
      }
    }
    place(k, M, sx, sy, sz);
  }
}

// The smallest previous |a| of every cell, leaf cells from their particles.
void smallest_acceleration(const tree::Octree& t, ConstVec3Span prev, Cells& c) {
  const auto& nodes = t.nodes();
  c.a_min.assign(nodes.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = nodes.size(); k-- > 0;) {
    const tree::Node& nd = nodes[k];
    double a = std::numeric_limits<double>::infinity();
    if (c.role[k] == Cells::leaf) {
      for (std::uint32_t i = nd.first; i < nd.last; ++i)
        a = std::min(
            a, std::sqrt(prev.x[i] * prev.x[i] + prev.y[i] * prev.y[i] + prev.z[i] * prev.z[i]));
    } else if (c.role[k] == Cells::internal) {
      for (std::uint32_t ch = nd.child; ch < nd.child + nd.nchild; ++ch)
        a = std::min(a, c.a_min[ch]);
    }
    c.a_min[k] = a;
  }
}

// The dual-tree walk (Dehnen 2002, sec. 3.2), recording each interacting pair once.
struct Call {
  enum Kind : std::uint8_t { self, pair, cell_pair, leaf_pair } kind;
  std::uint32_t a, b;
};

class Walk {
 public:
  Walk(const std::vector<tree::Node>& nodes, const Cells& c, const Opening& o)
      : nodes_(nodes),
        c_(c),
        theta2_(o.theta * o.theta),
        order_(o.order),
        adaptive_(o.accuracy > 0 && !c.a_min.empty()),
        limit_(o.accuracy / (8.0 * o.G)) {}

  /// One level of the recursion: `call`'s sub-calls and results, in order, into `out`.
  void expand(const Call& call, std::vector<Call>& out) const {
    if (call.kind == Call::self) {
      const tree::Node& na = nodes_[call.a];
      if (c_.is_leaf(call.a)) {
        out.push_back({Call::leaf_pair, call.a, call.a});
        return;
      }
      for (std::uint32_t i = na.child; i < na.child + na.nchild; ++i)
        out.push_back({Call::self, i, i});
      for (std::uint32_t i = na.child; i < na.child + na.nchild; ++i)
        for (std::uint32_t j = i + 1; j < na.child + na.nchild; ++j)
          out.push_back({Call::pair, i, j});
      return;
    }
    if (call.kind != Call::pair) {
      out.push_back(call);
      return;
    }
    const std::uint32_t a = call.a, b = call.b;
    if (well_separated(a, b)) {
      out.push_back({Call::cell_pair, a, b});
      return;
    }
    const tree::Node &na = nodes_[a], &nb = nodes_[b];
    if (c_.is_leaf(a) && c_.is_leaf(b)) {
      out.push_back({Call::leaf_pair, a, b});
      return;
    }
    if (split_first(a, b))
      for (std::uint32_t i = na.child; i < na.child + na.nchild; ++i)
        out.push_back({Call::pair, i, b});
    else
      for (std::uint32_t j = nb.child; j < nb.child + nb.nchild; ++j)
        out.push_back({Call::pair, a, j});
  }

  /// The whole recursion below `call`, its pairs appended in walk order.
  void run(const Call& call, std::vector<CellPair>& m2l, std::vector<CellPair>& p2p) const {
    switch (call.kind) {
      case Call::cell_pair:
        m2l.push_back({call.a, call.b});
        return;
      case Call::leaf_pair:
        p2p.push_back({call.a, call.b});
        return;
      case Call::self:
        self(call.a, m2l, p2p);
        return;
      case Call::pair:
        pair(call.a, call.b, m2l, p2p);
        return;
    }
  }

 private:
  bool well_separated(std::uint32_t a, std::uint32_t b) const {
    const tree::Node &na = nodes_[a], &nb = nodes_[b];
    const double dx = c_.cx[a] - c_.cx[b], dy = c_.cy[a] - c_.cy[b], dz = c_.cz[a] - c_.cz[b];
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double bb = c_.b[a] + c_.b[b];
    if (!(bb * bb < theta2_ * d2)) return false;
    if (adaptive_) {  // E_AB <= accuracy a_min(A) and E_BA <= accuracy a_min(B)  (fmm.hpp)
      const double r = std::sqrt(d2);
      double q = std::max(c_.b[a], c_.b[b]) / (bb * d2);
      for (int k = 0; k < order_; ++k) q *= bb / r;
      if (!(q * c_.m[b] <= limit_ * c_.a_min[a] && q * c_.m[a] <= limit_ * c_.a_min[b]))
        return false;
    }
    return tree::beyond_supports(na, nb);
  }

  // Split a (not b) when a is not a leaf and is the larger (ties: the lower index).
  bool split_first(std::uint32_t a, std::uint32_t b) const {
    return !c_.is_leaf(a) && (c_.is_leaf(b) || c_.b[a] > c_.b[b] || (c_.b[a] == c_.b[b] && a < b));
  }

  void self(std::uint32_t a, std::vector<CellPair>& m2l, std::vector<CellPair>& p2p) const {
    const tree::Node& na = nodes_[a];
    if (c_.is_leaf(a)) {
      p2p.push_back({a, a});
      return;
    }
    for (std::uint32_t i = na.child; i < na.child + na.nchild; ++i) self(i, m2l, p2p);
    for (std::uint32_t i = na.child; i < na.child + na.nchild; ++i)
      for (std::uint32_t j = i + 1; j < na.child + na.nchild; ++j) pair(i, j, m2l, p2p);
  }

  void pair(std::uint32_t a, std::uint32_t b, std::vector<CellPair>& m2l,
            std::vector<CellPair>& p2p) const {
    if (well_separated(a, b)) {
      m2l.push_back({a, b});
      return;
    }
    const tree::Node &na = nodes_[a], &nb = nodes_[b];
    if (c_.is_leaf(a) && c_.is_leaf(b)) {
      p2p.push_back({a, b});
      return;
    }
    if (split_first(a, b))
      for (std::uint32_t i = na.child; i < na.child + na.nchild; ++i) pair(i, b, m2l, p2p);
    else
      for (std::uint32_t j = nb.child; j < nb.child + nb.nchild; ++j) pair(a, j, m2l, p2p);
  }

  const std::vector<tree::Node>& nodes_;
  const Cells& c_;
  double theta2_;
  int order_;
  bool adaptive_;
  double limit_;  ///< accuracy / (8 G)
};

// The walk in parallel with a fixed result: the first levels of the recursion are unrolled
// into a list of independent calls (a fixed length, not one set by the thread count), each
// call is walked on its own, and the pairs are joined in the list's order.
void walk(const std::vector<tree::Node>& nodes, Cells& c, const Opening& opening) {
  constexpr std::size_t target_calls = 1024;
  const Walk w(nodes, c, opening);
  std::vector<Call> calls{{Call::self, 0, 0}}, next;
  for (bool open = true; open && calls.size() < target_calls;) {
    next.clear();
    for (const Call& call : calls) w.expand(call, next);
    open = std::any_of(next.begin(), next.end(),
                       [](const Call& k) { return k.kind == Call::self || k.kind == Call::pair; });
    calls.swap(next);
  }
  const auto nc = static_cast<std::int64_t>(calls.size());
  c.m2l.assign(calls.size(), {});
  c.p2p.assign(calls.size(), {});
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t k = 0; k < nc; ++k) {
    const auto i = static_cast<std::size_t>(k);
    w.run(calls[i], c.m2l[i], c.p2p[i]);
  }
}

// Both sides of each pair, in walk order: the list of cell k is
// entry[offset[slot(k)] .. offset[slot(k) + 1]), slot the identity or the leaf position.
template <class Slot>
void both_sides(const std::vector<std::vector<CellPair>>& pairs, std::size_t cells, Slot slot,
                std::vector<std::uint32_t>& offset, std::vector<std::uint32_t>& entry) {
  offset.assign(cells + 1, 0);
  for (const auto& part : pairs)
    for (const CellPair& p : part) {
      ++offset[slot(p.a) + 1];
      if (p.a != p.b) ++offset[slot(p.b) + 1];
    }
  for (std::size_t k = 0; k < cells; ++k) offset[k + 1] += offset[k];
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
  entry.resize(offset.back());
  for (const auto& part : pairs)
    for (const CellPair& p : part) {
      entry[fill[slot(p.a)]++] = p.b;
      if (p.a != p.b) entry[fill[slot(p.b)]++] = p.a;
    }
}

template <int P>
void expansions(const tree::Octree& t, ConstVec3Span x, std::span<const double> mass,
                const Cells& c, const std::vector<std::uint8_t>& needed,
                std::span<const std::uint8_t> active, Vec3Span acc_out, std::span<double> phi_out) {
  using Coeffs = expansion::Coefficients<P>;
  constexpr int N = expansion::size_of(P);
  const auto& nodes = t.nodes();
  const std::size_t nn = nodes.size();
  std::vector<Coeffs> M(nn + 1), L(nn);  // M[nn]: zero moments for a batch's unused lanes

  // Multipoles: leaf cells from their particles (P2M), parents from their children (M2M).
  const auto nl = static_cast<std::int64_t>(c.leaves.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t l = 0; l < nl; ++l) {
    const std::uint32_t k = c.leaves[static_cast<std::size_t>(l)];
    Coeffs acc{}, pw;
    for (std::uint32_t i = nodes[k].first; i < nodes[k].last; ++i) {
      expansion::powers<P>(x.x[i] - c.cx[k], x.y[i] - c.cy[k], x.z[i] - c.cz[k], pw);
      for (int n = 0; n < N; ++n) acc[n] += mass[i] * pw[n];
    }
    M[k] = acc;
  }
  for (std::size_t k = nn; k-- > 0;) {
    if (c.role[k] != Cells::internal) continue;
    const tree::Node& nd = nodes[k];
    Coeffs acc{}, dp;
    for (std::uint32_t ch = nd.child; ch < nd.child + nd.nchild; ++ch) {
      expansion::powers<P>(c.cx[ch] - c.cx[k], c.cy[ch] - c.cy[k], c.cz[ch] - c.cz[k], dp);
      expansion::shift_multipole<P>(M[ch], dp, acc);
    }
    M[k] = acc;
  }

  // M2L: every cell that holds an active particle sums its own list, in walk order, in
  // batches of `lanes` sources (expansion::multipole_to_local_batch).
  constexpr int lanes = 8;
  std::vector<std::uint32_t> offset, entry;
  both_sides(
      c.m2l, nn, [](std::uint32_t k) { return k; }, offset, entry);
  const auto snn = static_cast<std::int64_t>(nn);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::int64_t kk = 0; kk < snn; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    if (!needed[k] || offset[k] == offset[k + 1]) continue;
    Coeffs acc{};
    alignas(64) double rx[lanes], ry[lanes], rz[lanes], Mb[N][lanes];
    for (std::uint32_t e0 = offset[k]; e0 < offset[k + 1]; e0 += lanes) {
      const std::uint32_t count = std::min<std::uint32_t>(lanes, offset[k + 1] - e0);
      // Unused lanes take the zero moments of the extra entry M[nn] and r = (1, 0, 0).
      std::uint32_t src[lanes];
      for (std::uint32_t w = 0; w < lanes; ++w) {
        src[w] = w < count ? entry[e0 + w] : static_cast<std::uint32_t>(nn);
        const bool used = w < count;
        rx[w] = used ? c.cx[k] - c.cx[src[w]] : 1.0;
        ry[w] = used ? c.cy[k] - c.cy[src[w]] : 0.0;
        rz[w] = used ? c.cz[k] - c.cz[src[w]] : 0.0;
      }
      const double* moments = M.data()->data();
      for (int n = 0; n < N; ++n) {
#pragma omp simd
        for (std::uint32_t w = 0; w < lanes; ++w)
          Mb[n][w] = moments[static_cast<std::size_t>(src[w]) * N + static_cast<std::size_t>(n)];
      }
      expansion::multipole_to_local_batch<P, lanes>(rx, ry, rz, Mb, acc);
    }
    L[k] = acc;
  }

  // L2L: parents come before their children in the node array.
  for (std::size_t k = 0; k < nn; ++k) {
    if (c.role[k] != Cells::internal || !needed[k]) continue;
    const tree::Node& nd = nodes[k];
    for (std::uint32_t ch = nd.child; ch < nd.child + nd.nchild; ++ch) {
      if (!needed[ch]) continue;
      Coeffs tp;
      expansion::powers<P>(c.cx[ch] - c.cx[k], c.cy[ch] - c.cy[k], c.cz[ch] - c.cz[k], tp);
      expansion::shift_local<P>(L[k], tp, L[ch]);
    }
  }

  // L2P: Phi = -sum L_k s^k (the expansions carry +1/r), a = -grad Phi.
#pragma omp parallel for schedule(static)
  for (std::int64_t l = 0; l < nl; ++l) {
    const std::uint32_t k = c.leaves[static_cast<std::size_t>(l)];
    if (!needed[k]) continue;
    Coeffs sp;
    for (std::uint32_t i = nodes[k].first; i < nodes[k].last; ++i) {
      if (!active.empty() && !active[i]) continue;
      expansion::powers<P>(x.x[i] - c.cx[k], x.y[i] - c.cy[k], x.z[i] - c.cz[k], sp);
      double phi, g[3];
      expansion::evaluate_local<P>(L[k], sp, phi, g);
      phi_out[i] = -phi;
      acc_out.x[i] = g[0];
      acc_out.y[i] = g[1];
      acc_out.z[i] = g[2];
    }
  }
}

}  // namespace

FarField far_field(const tree::Octree& t, ConstVec3Span x, std::span<const double> mass,
                   const Opening& opening, std::span<const std::uint8_t> active, Vec3Span acc,
                   std::span<double> phi) {
  const int order = opening.order;
  if (order < min_order || order > max_order)
    throw std::invalid_argument("fmm: expansion order " + std::to_string(order) +
                                " outside [1, 6]");
  FarField out;
  const std::size_t n = x.x.size();
  const auto& nodes = t.nodes();
  out.near.near_offset.assign(1, 0);
  if (n == 0 || nodes.empty()) return out;
  Cells c;
  assign_roles(t, opening.leaf_size, c);
  centres(t, x, mass, c);
  if (opening.accuracy > 0 && !opening.previous_acc.x.empty())
    smallest_acceleration(t, opening.previous_acc, c);
  walk(nodes, c, opening);
  for (const auto& part : c.m2l) out.cell_interactions += part.size();
  // Leaf pairs as lists per leaf cell.
  out.near.cells = c.leaves;
  both_sides(
      c.p2p, c.leaves.size(), [&](std::uint32_t k) { return static_cast<std::size_t>(c.slot[k]); },
      out.near.near_offset, out.near.near_cell);
  // Cells that hold an active particle: only their expansions are needed.
  std::vector<std::uint8_t> needed(nodes.size(), 0);
  for (std::size_t k = nodes.size(); k-- > 0;) {
    const tree::Node& nd = nodes[k];
    if (c.role[k] == Cells::leaf)
      needed[k] = tree::any_marked(nd, active) ? 1 : 0;
    else if (c.role[k] == Cells::internal)
      for (std::uint32_t ch = nd.child; ch < nd.child + nd.nchild; ++ch) needed[k] |= needed[ch];
  }
  using Expansions = void (*)(const tree::Octree&, ConstVec3Span, std::span<const double>,
                              const Cells&, const std::vector<std::uint8_t>&,
                              std::span<const std::uint8_t>, Vec3Span, std::span<double>);
  constexpr Expansions by_order[] = {expansions<1>, expansions<2>, expansions<3>,
                                     expansions<4>, expansions<5>, expansions<6>};
  by_order[order - 1](t, x, mass, c, needed, active, acc, phi);
  return out;
}

}  // namespace sph::gravity::fmm
