#include "sph/parallel/distributed_gravity.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/gravity/tree_walk.hpp"
#include "sph/parallel/essential_tree.hpp"
#include "sph/parallel/rank_tree.hpp"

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
  Assembly(const RankTree& t, Layout layout, std::vector<std::span<const double>> own)
      : t_(t), layout_(layout), own_(std::move(own)), own_leaves_(t.own_leaves()) {}

  void import(std::uint32_t leaf, std::vector<double> columns) {
    imported_[leaf] = std::move(columns);
  }

  void assemble() {
    cols_.assign(layout_.columns(), {});
    global_.clear();
    nodes_ = t_.nodes;
    local_first_.clear();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> held;  // (global first, node)
    for (const std::uint32_t k : own_leaves_) held.emplace_back(t_.nodes[k].first, k);
    for (const auto& [k, v] : imported_) held.emplace_back(t_.nodes[k].first, k);
    std::sort(held.begin(), held.end());
    const std::size_t lo = t_.first_local();
    for (const auto& [first, k] : held) {
      tree::Node& nd = nodes_[k];
      const std::uint32_t count = nd.count(), at = static_cast<std::uint32_t>(global_.size());
      local_first_[k] = at;
      if (t_.owns(k)) {
        const std::size_t from = nd.first - lo;
        for (std::size_t c = 0; c < cols_.size(); ++c)
          cols_[c].insert(cols_[c].end(), own_[c].begin() + static_cast<std::ptrdiff_t>(from),
                          own_[c].begin() + static_cast<std::ptrdiff_t>(from + count));
      } else {
        const std::vector<double>& v = imported_.at(k);
        for (std::size_t c = 0; c < cols_.size(); ++c)
          cols_[c].insert(cols_[c].end(), v.begin() + static_cast<std::ptrdiff_t>(c * count),
                          v.begin() + static_cast<std::ptrdiff_t>((c + 1) * count));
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
  /// Where held leaf k's particles start in the arrays.
  std::uint32_t local_first(std::uint32_t leaf) const { return local_first_.at(leaf); }
  /// Where this rank's own particles start in the arrays (they are contiguous).
  std::size_t own_offset() const {
    const auto it = std::lower_bound(global_.begin(), global_.end(),
                                     static_cast<std::uint32_t>(t_.first_local()));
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
  const RankTree& t_;
  Layout layout_;
  std::vector<std::span<const double>> own_;
  std::vector<std::uint32_t> own_leaves_;
  std::map<std::uint32_t, std::vector<double>> imported_;
  std::vector<std::vector<double>> cols_;
  std::vector<std::uint32_t> global_;  // each held particle's global index, ascending
  std::vector<tree::Node> nodes_;      // leaves renumbered
  std::unordered_map<std::uint32_t, std::uint32_t> local_first_;  // per held leaf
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

// Trivially copyable records (probes, indices) as bytes and back.
template <class T>
std::vector<std::byte> to_bytes(std::span<const T> v) {
  std::vector<std::byte> out(v.size() * sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), v.data(), out.size());
  return out;
}
template <class T>
std::vector<T> from_bytes(std::span<const std::byte> in) {
  if (in.size() % sizeof(T) != 0) throw std::runtime_error("distributed gravity: a cut list");
  std::vector<T> out(in.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), in.data(), in.size());
  return out;
}

// Consecutive sink groups merged into boxes of up to `most` particles (each cluster's first
// group in `begins`, and the end last). A box holding a group opens every node the group's
// walk opens (gravity::Probe), so a cluster's walk tells whether its groups' walks may need
// anything of a subtree.
std::vector<tree::Node> clusters(std::span<const tree::Node> groups, std::uint32_t most,
                                 std::vector<std::size_t>& begins) {
  std::vector<tree::Node> out;
  begins.clear();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const tree::Node& g = groups[i];
    if (!out.empty() && out.back().last == g.first && out.back().count() + g.count() <= most) {
      tree::enclose(out.back(), g);
      out.back().last = g.last;
    } else {
      out.push_back(g);
      begins.push_back(i);
    }
  }
  begins.push_back(groups.size());
  return out;
}

// Groups' particles per cluster, in units of the group size: a cluster's probe asks each
// rank whether the walks of its groups may need anything of its subtrees (a superset: the
// criteria are monotone), and only the groups of the clusters that do send their own probes.
// Exact group probes alone would cost a probe per group to every rank; clusters alone (the
// superset) held 0.757 instead of 0.602 of a 48 000-particle cloud's particles on 2 ranks
// (tests/mpi/gravity.cpp).
constexpr std::uint32_t cluster_size = 128;

// This rank's results from the walk's arrays (its particles from `own_at`), and the
// potential energy of every rank's active particles, summed exactly.
double own_results(std::span<const std::uint8_t> sinks, std::size_t own_at,
                   std::span<const double> mass, const std::vector<double>& ax,
                   const std::vector<double>& ay, const std::vector<double>& az,
                   const std::vector<double>& phi, Vec3Span acc_out, std::span<double> pot_out,
                   const Communicator& comm) {
  ExactSum energy;
  for (std::size_t i = 0; i < mass.size(); ++i) {
    if (!sinks[own_at + i]) continue;
    acc_out.x[i] = ax[own_at + i];
    acc_out.y[i] = ay[own_at + i];
    acc_out.z[i] = az[own_at + i];
    if (!pot_out.empty()) pot_out[i] = phi[own_at + i];
    energy.add(0.5 * mass[i] * phi[own_at + i]);
  }
  comm.sum(energy);
  return energy.value();
}

// Direct summation sums every pair: every rank takes every particle's inputs, in rank order
// (the global order, in which the serial call sums its sources), and sums its own sinks; the
// grad-h pass (each source's zeta) runs on every rank over all. The reference solver, for
// small N: memory per rank is the whole set.
gravity::GravityResult direct_over_ranks(ConstVec3Span x, std::span<const double> mass,
                                         std::span<const double> h,
                                         const gravity::GravityConfig& cfg, Vec3Span acc_out,
                                         std::span<double> pot_out,
                                         const gravity::GradHTerms& grad_h,
                                         std::span<const std::uint8_t> active,
                                         const Communicator& comm) {
  const std::size_t n = x.x.size();
  const auto own_at = static_cast<std::size_t>(comm.sum_before(static_cast<std::int64_t>(n)));
  const std::vector<double> ax_in = comm.gather_all(x.x), ay_in = comm.gather_all(x.y),
                            az_in = comm.gather_all(x.z), m_in = comm.gather_all(mass);
  const std::vector<double> h_in =
      comm.any(!h.empty()) ? comm.gather_all(h) : std::vector<double>{};
  std::vector<double> omega, density;
  gravity::GradHTerms all_grad_h = grad_h;
  if (comm.any(grad_h.active())) {
    omega = comm.gather_all(grad_h.omega);
    density = comm.gather_all(grad_h.density);
    all_grad_h.omega = omega;
    all_grad_h.density = density;
  }
  const std::size_t total = m_in.size();
  std::vector<std::uint8_t> sinks(total, 0);
  for (std::size_t i = 0; i < n; ++i) sinks[own_at + i] = active.empty() || active[i] ? 1 : 0;
  std::vector<double> ax(total), ay(total), az(total), phi(total);
  gravity::GravityResult r =
      gravity::compute_gravity(ConstVec3Span{ax_in, ay_in, az_in}, m_in, h_in, cfg,
                               Vec3Span{ax, ay, az}, phi, {}, all_grad_h, nullptr, sinks);
  r.potential_energy = own_results(sinks, own_at, mass, ax, ay, az, phi, acc_out, pot_out, comm);
  r.particles_held = total;
  return r;
}

}  // namespace

gravity::GravityResult distributed_gravity(std::span<const std::uint64_t> keys, ConstVec3Span x,
                                           std::span<const double> mass, std::span<const double> h,
                                           const gravity::GravityConfig& cfg, Vec3Span acc_out,
                                           std::span<double> pot_out, ConstVec3Span prev,
                                           const gravity::GradHTerms& grad_h,
                                           std::span<const std::uint8_t> active,
                                           const Communicator& comm) {
  if (cfg.mode == gravity::GravityMode::direct)
    return direct_over_ranks(x, mass, h, cfg, acc_out, pot_out, grad_h, active, comm);
  if (cfg.mode != gravity::GravityMode::tree)
    throw InputError("gravity",
                     "over several ranks self-gravity is the tree code's or "
                     "direct summation's only");
  const std::size_t n = x.x.size();
  if (keys.size() != n || (!active.empty() && active.size() != n) || acc_out.x.size() != n ||
      (!pot_out.empty() && pot_out.size() != n))
    throw std::invalid_argument("distributed gravity: one key, flag and result per particle");
  const auto P = static_cast<std::size_t>(comm.size());
  const auto me = static_cast<std::size_t>(comm.rank());
  gravity::GravityResult res;
  double t0 = now();
  std::vector<double> reach, no_h;
  {
    const gravity::TreeWalk own(x, mass, h, cfg, prev, grad_h);  // checks as compute_gravity
    reach.assign(own.reach().begin(), own.reach().end());
  }
  RankTree t = build_rank_tree(keys, x, mass, reach, 1.0, cfg.leaf_size, comm);
  const auto lo = static_cast<std::uint32_t>(t.first_local());
  const auto hi = static_cast<std::uint32_t>(t.first_local() + n);

  // The columns every rank sends and expects, agreed (a rank without particles has empty
  // spans for all of them).
  const Layout lay{comm.any(!h.empty()),
                   comm.any(grad_h.active()) && cfg.softening != gravity::SofteningKind::fixed,
                   comm.any(!prev.x.empty())};
  if (!lay.has_h) no_h.assign(n, 0.0);
  std::vector<std::span<const double>> own{x.x, x.y, x.z, mass, lay.has_h ? h : no_h};
  if (lay.grad_h) own.insert(own.end(), {grad_h.omega, grad_h.density});
  if (lay.previous) own.insert(own.end(), {prev.x, prev.y, prev.z});
  Assembly as(t, lay, own);
  const std::size_t ncol = lay.columns();
  auto import_columns = [&](std::uint32_t k, std::vector<double> v) { as.import(k, std::move(v)); };
  // Per rank: the leaves sent to it marked near (in the order sent) and received from it.
  std::vector<std::vector<std::uint32_t>> near_sent(P), near_got(P);
  std::vector<std::vector<std::uint32_t>> sent_whole(P);  // local roots sent whole in round 1

  // The serial groups that hold a particle of this rank (groups of the top and of this rank's
  // subtrees are the serial ones: a pruned local root of another rank makes a group of its
  // own, outside this rank's range), and round 1: the other ranks' part of those that
  // straddle a domain boundary, whole subtrees of their local roots.
  std::vector<tree::Node> mine;
  for (const tree::Node& g : tree::group_nodes(t.nodes, cfg.group_size))
    if (g.last > lo && g.first < hi) mine.push_back(g);
  {
    std::vector<std::vector<std::uint32_t>> wanted(P);
    for (const tree::Node& g : mine) {
      if (g.first >= lo && g.last <= hi) continue;
      for (std::uint32_t k = 0; k < t.top_count; ++k) {
        const std::int32_t o = t.top_owner[k];
        const tree::Node& nd = t.nodes[k];
        if (o >= 0 && o != comm.rank() && nd.first >= g.first && nd.last <= g.last)
          wanted[static_cast<std::size_t>(o)].push_back(k);
      }
    }
    std::vector<std::vector<std::byte>> requests(P);
    for (std::size_t r = 0; r < P; ++r) requests[r] = to_bytes<std::uint32_t>(wanted[r]);
    const auto asked = comm.exchange(requests);
    std::vector<std::vector<std::byte>> pieces(P);
    for (std::size_t r = 0; r < P; ++r) {
      for (const std::uint32_t k : from_bytes<std::uint32_t>(asked[r])) {
        if (k >= t.top_count || t.top_owner[k] != comm.rank())
          throw std::runtime_error("distributed gravity: a request for a node not owned here");
        pack_subtree(t, k, {}, own, pieces[r], near_sent[r]);
        sent_whole[r].push_back(k);
      }
    }
    const auto got = comm.exchange(pieces);
    for (std::size_t r = 0; r < P; ++r)
      unpack_subtrees(t, got[r], ncol, import_columns, near_got[r]);
  }
  as.assemble();

  // The sink groups as the serial run splits them, those with a particle of this rank, and
  // probes for clusters of them; each rank walks every other rank's probes over its
  // subtrees and sends what they open (round 2).
  std::vector<tree::Node> pieces;
  auto active_here = [&](const Assembly& a) {
    std::vector<std::uint8_t> mask(a.size(), 0);
    const std::size_t at = a.own_offset();
    for (std::size_t i = 0; i < n; ++i) mask[at + i] = active.empty() || active[i] ? 1 : 0;
    return mask;
  };
  std::vector<gravity::Probe> fine, coarse;  // per sink group, per cluster of them
  std::vector<std::size_t> begins;           // each cluster's first group
  {
    const gravity::TreeWalk w(as.position(), as.column(3), as.h(), cfg, as.previous(),
                              as.grad_h(grad_h));
    const std::size_t own_at = as.own_offset();
    std::vector<tree::Node> split =
        w.split_groups(renumbered(mine, [&](std::uint32_t j) { return as.local(j); }));
    std::erase_if(split,
                  [&](const tree::Node& g) { return g.last <= own_at || g.first >= own_at + n; });
    const std::vector<std::uint8_t> mask = active_here(as);
    fine = w.probes(split, mask);
    coarse = w.probes(clusters(split, cluster_size * cfg.group_size, begins), mask);
    pieces = renumbered(split, [&](std::uint32_t j) { return as.global(j); });
  }
  {
    // 2a: the clusters' probes to every rank; each answers which of them reach its subtrees
    // (open or sum one of its local roots).
    const gravity::WalkTree wt{t.nodes, &t.moments};
    std::vector<std::uint8_t> watched(t.nodes.size(), 0);
    for (std::size_t k = 0; k < t.top_count; ++k) watched[k] = t.top_owner[k] == comm.rank();
    const auto theirs =
        comm.exchange(std::vector<std::vector<std::byte>>(P, to_bytes<gravity::Probe>(coarse)));
    std::vector<std::vector<std::byte>> reaching(P);
    for (std::size_t r = 0; r < P; ++r) {
      if (r == me || theirs[r].empty()) continue;
      std::vector<std::uint8_t> touched;
      gravity::probe_walks(wt, cfg, lay.previous, from_bytes<gravity::Probe>(theirs[r]), watched,
                           &touched);
      std::vector<std::uint32_t> hits;
      for (std::size_t q = 0; q < touched.size(); ++q)
        if (touched[q]) hits.push_back(static_cast<std::uint32_t>(q));
      reaching[r] = to_bytes<std::uint32_t>(hits);
    }
    // 2b: the groups' own probes of those clusters to the ranks they reach, which send the
    // pieces of their subtrees the groups' walks open.
    const auto reached = comm.exchange(reaching);
    std::vector<std::vector<std::byte>> asked(P);
    for (std::size_t s = 0; s < P; ++s) {
      std::vector<gravity::Probe> list;
      for (const std::uint32_t c : from_bytes<std::uint32_t>(reached[s])) {
        if (c + 1 >= begins.size())
          throw std::runtime_error("distributed gravity: an answer for a cluster that is none");
        list.insert(list.end(), fine.begin() + static_cast<std::ptrdiff_t>(begins[c]),
                    fine.begin() + static_cast<std::ptrdiff_t>(begins[c + 1]));
      }
      asked[s] = to_bytes<gravity::Probe>(list);
    }
    const auto to_walk = comm.exchange(asked);
    std::vector<std::vector<std::byte>> out(P);
    for (std::size_t r = 0; r < P; ++r) {
      if (r == me || to_walk[r].empty()) continue;
      const std::vector<std::uint8_t> marks =
          gravity::probe_walks(wt, cfg, lay.previous, from_bytes<gravity::Probe>(to_walk[r]));
      for (std::uint32_t k = 0; k < t.top_count; ++k)
        if (t.top_owner[k] == comm.rank() && marks[k] != 0 &&
            std::find(sent_whole[r].begin(), sent_whole[r].end(), k) == sent_whole[r].end())
          pack_subtree(t, k, marks, own, out[r], near_sent[r]);
    }
    const auto got = comm.exchange(out);
    for (std::size_t r = 0; r < P; ++r)
      unpack_subtrees(t, got[r], ncol, import_columns, near_got[r]);
  }
  as.assemble();

  gravity::TreeWalk w(as.position(), as.column(3), as.h(), cfg, as.previous(), as.grad_h(grad_h));
  const gravity::WalkTree wt{as.nodes(), &t.moments};
  const std::vector<tree::Node> groups =
      renumbered(pieces, [&](std::uint32_t j) { return as.local(j); });
  res.seconds_tree = now() - t0;
  res.seconds_grad_h = w.zeta(wt, groups);
  if (lay.grad_h) {  // Round 3: the owners' z of the near leaves sent.
    t0 = now();
    const std::span<double> zo = w.zeta_over_omega();
    const std::size_t own_at = as.own_offset();
    std::vector<std::vector<std::byte>> out(P);
    for (std::size_t r = 0; r < P; ++r)
      for (const std::uint32_t k : near_sent[r]) {
        const tree::Node& nd = t.nodes[k];
        const std::size_t at = out[r].size(), from = own_at + (nd.first - lo);
        out[r].resize(at + nd.count() * sizeof(double));
        std::memcpy(out[r].data() + at, zo.data() + from, nd.count() * sizeof(double));
      }
    const auto got = comm.exchange(out);
    for (std::size_t r = 0; r < P; ++r) {
      std::size_t at = 0;
      for (const std::uint32_t k : near_got[r]) {
        const std::size_t count = t.nodes[k].count() * sizeof(double);
        if (at + count > got[r].size())
          throw std::runtime_error("distributed gravity: a cut answer");
        std::memcpy(zo.data() + as.local_first(k), got[r].data() + at, count);
        at += count;
      }
      if (at != got[r].size())
        throw std::runtime_error("distributed gravity: an answer longer than asked for");
    }
    res.seconds_grad_h += now() - t0;
  }

  const std::size_t m = as.size(), own_at = as.own_offset();
  std::vector<double> ax(m), ay(m), az(m), phi(m);
  const std::vector<std::uint8_t> sinks = active_here(as);
  const gravity::GravityResult r = w.walk(wt, groups, sinks, Vec3Span{ax, ay, az}, phi);
  res.potential_energy = own_results(sinks, own_at, mass, ax, ay, az, phi, acc_out, pot_out, comm);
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
  res.nodes_held = t.nodes.size();
  res.particles_held = m;
  return res;
}

}  // namespace sph::parallel
