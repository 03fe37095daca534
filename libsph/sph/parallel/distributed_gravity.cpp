#include "sph/parallel/distributed_gravity.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/gravity/tree_walk.hpp"
#include "sph/parallel/global_moments.hpp"
#include "sph/parallel/global_octree.hpp"

namespace sph::parallel {
namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The walk's per-particle inputs as columns: x y z m h, with the grad-h terms Omega and rho,
// with the relative criterion last step's acceleration.
struct Layout {
  bool has_h, grad_h, previous;
  std::size_t columns() const { return 5 + (grad_h ? 2 : 0) + (previous ? 3 : 0); }
  std::size_t omega() const { return 5; }
  std::size_t previous_x() const { return grad_h ? 7 : 5; }
};

// This rank's particles and the leaves it received, leaf by leaf in the global order; the
// node array with the held leaves' ranges renumbered into these arrays.
class Assembly {
 public:
  Assembly(const GlobalOctree& t, Layout layout, std::vector<std::span<const double>> own)
      : t_(t), layout_(layout), own_(std::move(own)) {}

  bool owned(std::uint32_t leaf) const {
    const std::uint32_t first = t_.nodes[leaf].first;
    return first >= t_.first_local && first < t_.first_local + t_.local_count;
  }
  bool held(std::uint32_t leaf) const { return owned(leaf) || imported_.count(leaf) != 0; }
  void import(std::uint32_t leaf, std::vector<double> columns) {
    imported_[leaf] = std::move(columns);
  }

  void assemble() {
    for (auto& c : cols_) c.clear();
    cols_.assign(layout_.columns(), {});
    global_.clear();
    nodes_ = t_.nodes;
    local_first_.assign(t_.nodes.size(), 0);
    for (const std::uint32_t k : t_.leaves) {
      tree::Node& nd = nodes_[k];
      const std::uint32_t count = nd.count(), at = static_cast<std::uint32_t>(global_.size());
      local_first_[k] = at;
      if (owned(k)) {
        const std::size_t from = nd.first - t_.first_local;
        for (std::size_t c = 0; c < cols_.size(); ++c)
          cols_[c].insert(cols_[c].end(), own_[c].begin() + static_cast<std::ptrdiff_t>(from),
                          own_[c].begin() + static_cast<std::ptrdiff_t>(from + count));
      } else if (const auto it = imported_.find(k); it != imported_.end()) {
        for (std::size_t c = 0; c < cols_.size(); ++c)
          cols_[c].insert(cols_[c].end(),
                          it->second.begin() + static_cast<std::ptrdiff_t>(c * count),
                          it->second.begin() + static_cast<std::ptrdiff_t>((c + 1) * count));
      } else {
        nd.first = nd.last = 0;  // not held: a walk never opens it
        continue;
      }
      for (std::uint32_t j = nd.first; j < nd.last; ++j) global_.push_back(j);
      nd.first = at;
      nd.last = at + count;
    }
  }

  std::size_t size() const { return global_.size(); }
  std::span<const double> column(std::size_t c) const { return cols_[c]; }
  ConstVec3Span position() const { return ConstVec3Span{cols_[0], cols_[1], cols_[2]}; }
  ConstVec3Span previous() const {
    if (!layout_.previous) return {};
    const std::size_t c = layout_.previous_x();
    return ConstVec3Span{cols_[c], cols_[c + 1], cols_[c + 2]};
  }
  std::span<const double> h() const {
    return layout_.has_h ? std::span<const double>(cols_[4]) : std::span<const double>{};
  }
  gravity::GradHTerms grad_h(const gravity::GradHTerms& like) const {
    gravity::GradHTerms g = like;
    if (!layout_.grad_h) return gravity::GradHTerms{};
    g.omega = cols_[layout_.omega()];
    g.density = cols_[layout_.omega() + 1];
    return g;
  }
  const std::vector<tree::Node>& nodes() const { return nodes_; }
  std::uint32_t local_first(std::uint32_t leaf) const { return local_first_[leaf]; }
  /// Where this rank's own particles start in the arrays (they are contiguous).
  std::size_t own_offset() const {
    const auto it = std::lower_bound(global_.begin(), global_.end(),
                                     static_cast<std::uint32_t>(t_.first_local));
    return static_cast<std::size_t>(it - global_.begin());
  }
  /// The local index of held global index j.
  std::uint32_t local(std::uint32_t j) const {
    const auto it = std::lower_bound(global_.begin(), global_.end(), j);
    if (it == global_.end() || *it != j)
      throw std::logic_error("distributed gravity: a particle of a sink group is not held");
    return static_cast<std::uint32_t>(it - global_.begin());
  }
  std::uint32_t global(std::uint32_t local) const { return global_[local]; }

 private:
  const GlobalOctree& t_;
  Layout layout_;
  std::vector<std::span<const double>> own_;
  std::map<std::uint32_t, std::vector<double>> imported_;
  std::vector<std::vector<double>> cols_;
  std::vector<std::uint32_t> global_;       // each held particle's global index, ascending
  std::vector<tree::Node> nodes_;           // leaves renumbered
  std::vector<std::uint32_t> local_first_;  // per leaf node
};

// Groups from one numbering to the other (the same particles, boxes and supports).
template <class F>
std::vector<tree::Node> renumbered(std::vector<tree::Node> groups, F&& map) {
  for (tree::Node& g : groups) {
    const std::uint32_t count = g.count();
    g.first = map(g.first);
    g.last = g.first + count;
  }
  return groups;
}

// One fetch round: `wanted` (leaf node indices, ascending) from their owners, each answered by
// `serve(leaf, out)` on the owner (it appends `per_particle` values for each of the leaf's
// particles), handed to `take(leaf, values)`.
template <class Serve, class Take>
void fetch(const GlobalOctree& t, std::span<const std::int64_t> offsets,
           const std::vector<std::uint32_t>& wanted, std::size_t per_particle,
           const Communicator& comm, Serve&& serve, Take&& take) {
  const auto P = static_cast<std::size_t>(comm.size());
  std::vector<std::vector<std::uint32_t>> asked(P);
  for (const std::uint32_t k : wanted) {
    const auto first = static_cast<std::int64_t>(t.nodes[k].first);
    const auto r = static_cast<std::size_t>(
        std::upper_bound(offsets.begin(), offsets.end(), first) - offsets.begin() - 1);
    asked[r].push_back(k);
  }
  std::vector<std::vector<std::byte>> requests(P);
  for (std::size_t r = 0; r < P; ++r) {
    requests[r].resize(asked[r].size() * sizeof(std::uint32_t));
    if (!asked[r].empty()) std::memcpy(requests[r].data(), asked[r].data(), requests[r].size());
  }
  const auto incoming = comm.exchange(requests);
  std::vector<std::vector<std::byte>> replies(P);
  std::vector<double> values;
  for (std::size_t r = 0; r < P; ++r) {
    values.clear();
    const std::size_t count = incoming[r].size() / sizeof(std::uint32_t);
    for (std::size_t e = 0; e < count; ++e) {
      std::uint32_t k = 0;
      std::memcpy(&k, incoming[r].data() + e * sizeof k, sizeof k);
      if (k >= t.nodes.size() || !t.nodes[k].leaf())
        throw std::runtime_error("distributed gravity: a request for a node that is no leaf");
      serve(k, values);
    }
    replies[r].resize(values.size() * sizeof(double));
    if (!values.empty()) std::memcpy(replies[r].data(), values.data(), replies[r].size());
  }
  const auto answers = comm.exchange(replies);
  for (std::size_t r = 0; r < P; ++r) {
    std::size_t at = 0;
    for (const std::uint32_t k : asked[r]) {
      const std::size_t n = per_particle * t.nodes[k].count();
      if (at + n * sizeof(double) > answers[r].size())
        throw std::runtime_error("distributed gravity: a cut answer");
      std::vector<double> v(n);
      if (n > 0) std::memcpy(v.data(), answers[r].data() + at, n * sizeof(double));
      at += n * sizeof(double);
      take(k, std::move(v));
    }
    if (at != answers[r].size())
      throw std::runtime_error("distributed gravity: an answer longer than asked for");
  }
}

// Consecutive sink groups merged into boxes of up to `most` particles, for the dry walk that
// lists the leaves to fetch. A box holding a group opens every node the group's walk opens
// (each criterion is monotone: the box is nearer every node, its support and its smallest old
// acceleration bound the group's), so walking the boxes lists a superset of the leaves, with
// a few of the walks.
std::vector<tree::Node> clusters(std::span<const tree::Node> groups, std::uint32_t most) {
  std::vector<tree::Node> out;
  for (const tree::Node& g : groups) {
    if (!out.empty() && out.back().last == g.first && out.back().count() + g.count() <= most) {
      tree::Node& c = out.back();
      for (int k = 0; k < 3; ++k) {
        c.lo[k] = std::min(c.lo[k], g.lo[k]);
        c.hi[k] = std::max(c.hi[k], g.hi[k]);
      }
      c.h_max = std::max(c.h_max, g.h_max);
      c.last = g.last;
    } else {
      out.push_back(g);
    }
  }
  return out;
}

// Groups' particles per cluster of the dry walk, in units of the group size. Measured on 2
// ranks, per gravity call on rank 0: on the giant-impact sample's scene at 2 x 50 000 the dry
// walk of every group took 52-74 ms (a quarter of the walk's time), of clusters of 8 groups
// 22-35 ms, of 32 groups 13-15 ms, of 128 groups 7-14 ms, with 510-589, 516-592, 516-592 and
// 516-593 leaves fetched; at contact in the 1e6 giant impact 32 groups took 257-276 ms and
// 128 groups 174-180 ms, fetching 3262-3414 leaves either way.
constexpr std::uint32_t cluster_size = 128;

}  // namespace

gravity::GravityResult distributed_gravity(std::span<const std::uint64_t> keys, ConstVec3Span x,
                                           std::span<const double> mass, std::span<const double> h,
                                           const gravity::GravityConfig& cfg, Vec3Span acc_out,
                                           std::span<double> pot_out, ConstVec3Span prev,
                                           const gravity::GradHTerms& grad_h,
                                           std::span<const std::uint8_t> active,
                                           const Communicator& comm) {
  if (cfg.mode != gravity::GravityMode::tree)
    throw InputError("gravity", "over several ranks self-gravity is the tree code's only");
  const std::size_t n = x.x.size();
  if (keys.size() != n || (!active.empty() && active.size() != n) || acc_out.x.size() != n ||
      (!pot_out.empty() && pot_out.size() != n))
    throw std::invalid_argument("distributed gravity: one key, flag and result per particle");
  gravity::GravityResult res;
  double t0 = now();
  std::vector<double> reach, no_h;
  {
    const gravity::TreeWalk own(x, mass, h, cfg, prev, grad_h);  // checks as compute_gravity
    reach.assign(own.reach().begin(), own.reach().end());
  }
  const GlobalOctree t = build_global_octree(keys, x, reach, 1.0, cfg.leaf_size, comm);
  const gravity::Moments mo = global_moments(t, x, mass, comm);
  std::vector<std::int64_t> offsets =
      comm.gather_all(std::vector<std::int64_t>{static_cast<std::int64_t>(n)});
  offsets.insert(offsets.begin(), 0);
  for (std::size_t r = 1; r < offsets.size(); ++r) offsets[r] += offsets[r - 1];
  const auto lo = static_cast<std::uint32_t>(t.first_local);
  const auto hi = static_cast<std::uint32_t>(t.first_local + n);

  const Layout lay{!h.empty(), grad_h.active() && cfg.softening != gravity::SofteningKind::fixed,
                   !prev.x.empty()};
  if (!lay.has_h) no_h.assign(n, 0.0);
  std::vector<std::span<const double>> own{x.x, x.y, x.z, mass, lay.has_h ? h : no_h};
  if (lay.grad_h) own.insert(own.end(), {grad_h.omega, grad_h.density});
  if (lay.previous) own.insert(own.end(), {prev.x, prev.y, prev.z});
  Assembly as(t, lay, own);
  const std::size_t ncol = lay.columns();
  // An owner answers from its own particles' columns (a leaf has one owner).
  auto serve_columns = [&](std::uint32_t k, std::vector<double>& out) {
    const std::size_t at = t.nodes[k].first - lo, count = t.nodes[k].count();
    for (std::size_t c = 0; c < ncol; ++c)
      out.insert(out.end(), own[c].begin() + static_cast<std::ptrdiff_t>(at),
                 own[c].begin() + static_cast<std::ptrdiff_t>(at + count));
  };
  auto import_columns = [&](std::uint32_t k, std::vector<double> v) { as.import(k, std::move(v)); };

  // The serial groups that hold a particle of this rank, and round 1: the other ranks' part
  // of those that straddle a domain boundary.
  std::vector<tree::Node> mine;
  for (const tree::Node& g : tree::group_nodes(t.nodes, cfg.group_size))
    if (g.last > lo && g.first < hi) mine.push_back(g);
  std::vector<std::uint32_t> wanted;
  for (const tree::Node& g : mine) {
    if (g.first >= lo && g.last <= hi) continue;
    // The group's leaves (leaves are in particle order).
    auto k = std::lower_bound(
        t.leaves.begin(), t.leaves.end(), g.first,
        [&](std::uint32_t leaf, std::uint32_t first) { return t.nodes[leaf].first < first; });
    for (; k != t.leaves.end() && t.nodes[*k].first < g.last; ++k)
      if (!as.owned(*k)) wanted.push_back(*k);
  }
  fetch(t, offsets, wanted, ncol, comm, serve_columns, import_columns);
  as.assemble();

  // The sink groups as the serial run splits them, those with a particle of this rank, and
  // the leaves their walks open (the same decisions as the sums below).
  std::vector<tree::Node> pieces;
  std::vector<std::uint32_t> opened, near;
  auto active_here = [&](const Assembly& a) {
    std::vector<std::uint8_t> mask(a.size(), 0);
    const std::size_t at = a.own_offset();
    for (std::size_t i = 0; i < n; ++i) mask[at + i] = active.empty() || active[i] ? 1 : 0;
    return mask;
  };
  {
    const gravity::TreeWalk w(as.position(), as.column(3), as.h(), cfg, as.previous(),
                              as.grad_h(grad_h));
    const std::size_t own_at = as.own_offset();
    std::vector<tree::Node> split =
        w.split_groups(renumbered(mine, [&](std::uint32_t j) { return as.local(j); }));
    std::erase_if(split,
                  [&](const tree::Node& g) { return g.last <= own_at || g.first >= own_at + n; });
    const gravity::WalkTree wt{as.nodes(), &mo};
    w.opened_leaves(wt, clusters(split, cluster_size * cfg.group_size), active_here(as), opened,
                    near);
    pieces = renumbered(split, [&](std::uint32_t j) { return as.global(j); });
    // Node indices of the walk are the global tree's.
  }
  // Round 2: the opened leaves' particles.
  wanted.clear();
  std::set_union(opened.begin(), opened.end(), near.begin(), near.end(),
                 std::back_inserter(wanted));
  std::erase_if(wanted, [&](std::uint32_t k) { return as.held(k); });
  fetch(t, offsets, wanted, ncol, comm, serve_columns, import_columns);
  as.assemble();

  gravity::TreeWalk w(as.position(), as.column(3), as.h(), cfg, as.previous(), as.grad_h(grad_h));
  const gravity::WalkTree wt{as.nodes(), &mo};
  const std::vector<tree::Node> groups =
      renumbered(pieces, [&](std::uint32_t j) { return as.local(j); });
  res.seconds_tree = now() - t0;
  res.seconds_grad_h = w.zeta(wt, groups);
  if (lay.grad_h) {  // Round 3: the owners' z of the near leaves held here.
    t0 = now();
    wanted.clear();
    for (const std::uint32_t k : near)
      if (!as.owned(k)) wanted.push_back(k);
    const std::span<double> zo = w.zeta_over_omega();
    fetch(
        t, offsets, wanted, 1, comm,
        [&](std::uint32_t k, std::vector<double>& out) {
          const std::uint32_t at = as.local_first(k);
          out.insert(out.end(), zo.begin() + at, zo.begin() + at + t.nodes[k].count());
        },
        [&](std::uint32_t k, std::vector<double> v) {
          std::copy(v.begin(), v.end(), zo.begin() + as.local_first(k));
        });
    res.seconds_grad_h += now() - t0;
  }

  const std::size_t m = as.size(), own_at = as.own_offset();
  std::vector<double> ax(m), ay(m), az(m), phi(m);
  const std::vector<std::uint8_t> sinks = active_here(as);
  const gravity::GravityResult r = w.walk(wt, groups, sinks, Vec3Span{ax, ay, az}, phi);
  ExactSum energy;
  for (std::size_t i = 0; i < n; ++i) {
    if (!sinks[own_at + i]) continue;
    acc_out.x[i] = ax[own_at + i];
    acc_out.y[i] = ay[own_at + i];
    acc_out.z[i] = az[own_at + i];
    if (!pot_out.empty()) pot_out[i] = phi[own_at + i];
    energy.add(0.5 * mass[i] * phi[own_at + i]);
  }
  comm.sum(energy);
  res.potential_energy = energy.value();
  std::array<std::int64_t, 4> counts{static_cast<std::int64_t>(r.particle_interactions),
                                     static_cast<std::int64_t>(r.near_interactions),
                                     static_cast<std::int64_t>(r.softened_interactions),
                                     static_cast<std::int64_t>(r.multipole_interactions)};
  comm.sum(counts);
  res.particle_interactions = static_cast<std::uint64_t>(counts[0]);
  res.near_interactions = static_cast<std::uint64_t>(counts[1]);
  res.softened_interactions = static_cast<std::uint64_t>(counts[2]);
  res.multipole_interactions = static_cast<std::uint64_t>(counts[3]);
  res.seconds_walk = r.seconds_walk;
  return res;
}

}  // namespace sph::parallel
