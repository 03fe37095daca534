#include "sph/gravity/tree_walk.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sph/core/error.hpp"
#include "sph/gravity/inputs.hpp"
#include "sph/gravity/pair_sums.hpp"
#include "sph/parallel/exact_sum.hpp"
#include "sph/tree/compact.hpp"

namespace sph::gravity {
namespace detail {

double support_of(const GravityConfig& cfg, double h);

Supports::Supports(const GravityConfig& config, std::span<const double> h, const GradHTerms& gh,
                   std::size_t n)
    : H(n) {
  const bool fixed = config.softening == SofteningKind::fixed;
  for (std::size_t i = 0; i < n; ++i) H[i] = support_of(config, fixed ? 0.0 : h[i]);
  // With fixed softening phi does not depend on h: the grad-h terms vanish.
  grad_h = gh.active() && !fixed;
  if (!grad_h) return;
  const double gamma_w = kernels::kernel_gamma(gh.kernel, 3);
  Hw.resize(n);
  reach.resize(n);
  zo.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    Hw[i] = gamma_w * h[i];
    reach[i] = std::max(H[i], Hw[i]);
  }
}

Inputs Supports::inputs(ConstVec3Span x, std::span<const double> mass, const GradHTerms& gh,
                        std::span<const std::uint8_t> active) const {
  return Inputs{
      x,     mass, H, Hw, zo, grad_h ? std::span<const double>(reach) : H, grad_h ? &gh : nullptr,
      active};
}

void check_sizes(std::size_t n, std::span<const double> mass, std::span<const double> h,
                 const GravityConfig& cfg, ConstVec3Span prev, const GradHTerms& gh) {
  auto bad = [](const std::string& what, std::size_t got, std::size_t n_) {
    throw InputError("gravity", what + ": " + std::to_string(got) + " values for " +
                                    std::to_string(n_) + " particles");
  };
  if (mass.size() != n) bad("mass", mass.size(), n);
  if (cfg.softening != SofteningKind::fixed && h.size() != n) bad("smoothing_length", h.size(), n);
  if (!prev.x.empty() && (prev.x.size() != n || prev.y.size() != n || prev.z.size() != n))
    bad("previous acceleration", prev.x.size(), n);
  if (cfg.mode != GravityMode::direct && !(cfg.theta > 0))
    throw InputError("gravity",
                     "opening angle theta = " + std::to_string(cfg.theta) + " must be positive");
  if (const std::string problem = solver_problem(cfg); !problem.empty())
    throw InputError("gravity", problem);
  if (cfg.softening == SofteningKind::fixed && !(cfg.epsilon >= 0))
    throw InputError(
        "gravity", "softening epsilon = " + std::to_string(cfg.epsilon) + " must be non-negative");
  if (!(cfg.relative_alpha >= 0))
    throw InputError("gravity", "relative opening criterion alpha = " +
                                    std::to_string(cfg.relative_alpha) + " must be >= 0");
  if (gh.active()) {
    if (gh.omega.size() != n) bad("grad-h Omega", gh.omega.size(), n);
    if (gh.density.size() != n) bad("grad-h density", gh.density.size(), n);
    if (gh.dimension != 3)
      throw InputError("gravity", "grad-h softening terms need 3 dimensions (got " +
                                      std::to_string(gh.dimension) + ")");
    if (cfg.softening != SofteningKind::fixed && cfg.pair != PairSoftening::average)
      throw InputError("gravity",
                       "grad-h softening terms need the average pair softening "
                       "(PairSoftening::average)");
  }
}

void check_outputs(std::size_t n, Vec3Span acc, std::span<double> pot) {
  if (acc.x.size() != n || acc.y.size() != n || acc.z.size() != n)
    throw InputError("gravity", "acceleration: " + std::to_string(acc.x.size()) + " values for " +
                                    std::to_string(n) + " particles");
  if (!pot.empty() && pot.size() != n)
    throw InputError("gravity", "potential: " + std::to_string(pot.size()) + " values for " +
                                    std::to_string(n) + " particles");
}

double potential_energy(const Inputs& in, std::span<const double> phi) {
  parallel::ExactSum e;
  for (std::size_t i = 0; i < phi.size(); ++i)
    if (in.is_active(static_cast<std::uint32_t>(i))) e.add(0.5 * in.mass[i] * phi[i]);
  return e.value();
}

}  // namespace detail

namespace {

using namespace pairs;
using detail::Inputs;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Multipole moments of the accepted nodes, packed per group for a contiguous loop.
struct Multipoles {
  std::vector<double> x, y, z, m, qxx, qxy, qxz, qyy, qyz, qzz;
  void clear() {
    for (auto* v : {&x, &y, &z, &m, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz}) v->clear();
  }
  std::size_t size() const { return x.size(); }
  void add(const Moments& mo, std::uint32_t k) {
    x.push_back(mo.cx[k]), y.push_back(mo.cy[k]), z.push_back(mo.cz[k]), m.push_back(mo.m[k]);
    qxx.push_back(mo.qxx[k]), qxy.push_back(mo.qxy[k]), qxz.push_back(mo.qxz[k]);
    qyy.push_back(mo.qyy[k]), qyz.push_back(mo.qyz[k]), qzz.push_back(mo.qzz[k]);
  }
};

// Monopole + traceless quadrupole field at the sink (without G):
// Phi = -M/r - (r.Q.r)/(2 r^5),  a = -M r/r^3 + Q r/r^5 - 5/2 (r.Q.r) r/r^7.
inline void sum_multipoles(double xi, double yi, double zi, const Multipoles& mp, double& ax,
                           double& ay, double& az, double& phi) {
  const std::size_t n = mp.size();
  const double *cx = mp.x.data(), *cy = mp.y.data(), *cz = mp.z.data(), *cm = mp.m.data();
  const double *qxx = mp.qxx.data(), *qxy = mp.qxy.data(), *qxz = mp.qxz.data(),
               *qyy = mp.qyy.data(), *qyz = mp.qyz.data(), *qzz = mp.qzz.data();
  double bx = 0, by = 0, bz = 0, bp = 0;
  SPH_GRAVITY_SIMD
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = xi - cx[k], dy = yi - cy[k], dz = zi - cz[k];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double ir = 1.0 / std::sqrt(r2);
    const double ir2 = ir * ir, ir3 = ir * ir2, ir5 = ir3 * ir2, ir7 = ir5 * ir2;
    const double qx = qxx[k] * dx + qxy[k] * dy + qxz[k] * dz;
    const double qy = qxy[k] * dx + qyy[k] * dy + qyz[k] * dz;
    const double qz = qxz[k] * dx + qyz[k] * dy + qzz[k] * dz;
    const double rqr = dx * qx + dy * qy + dz * qz;
    const double radial = -cm[k] * ir3 - 2.5 * rqr * ir7;
    bx += radial * dx + qx * ir5;
    by += radial * dy + qy * ir5;
    bz += radial * dz + qz * ir5;
    bp += -cm[k] * ir - 0.5 * rqr * ir5;
  }
  ax += bx, ay += by, az += bz, phi += bp;
}

// The walk of one sink group: each node used as a multipole (`multipole(k)`), or opened; an
// opened leaf goes to `far(node)` when every pair is beyond both supports (Newtonian), else to
// `near(node)`. The opening criteria are gravity.hpp's; both the sums and the probe walks
// that find what another rank's walks need over ranks (probe_walks) take their decisions
// from here.
struct Opening {
  std::span<const tree::Node> nodes;
  const Moments* mo;
  std::vector<double> size;  // longest side of each node's tight box
  double theta, G, alpha;
  bool relative;
  ConstVec3Span prev;
  Opening(const WalkTree& t, const GravityConfig& cfg, ConstVec3Span previous)
      : nodes(t.nodes),
        mo(t.moments),
        size(t.nodes.size()),
        theta(cfg.theta),
        G(cfg.G),
        alpha(cfg.relative_alpha),
        relative(cfg.relative_alpha > 0 && !previous.x.empty()),
        prev(previous) {
    for (std::size_t k = 0; k < nodes.size(); ++k)
      size[k] = std::max({nodes[k].hi[0] - nodes[k].lo[0], nodes[k].hi[1] - nodes[k].lo[1],
                          nodes[k].hi[2] - nodes[k].lo[2]});
  }
  // alpha times the smallest old acceleration of the group's particles (0 without the
  // relative criterion).
  double relative_limit(const tree::Node& grp) const {
    double a_min = std::numeric_limits<double>::infinity();
    if (relative)
      for (std::uint32_t i = grp.first; i < grp.last; ++i)
        a_min = std::min(a_min, std::sqrt(prev.x[i] * prev.x[i] + prev.y[i] * prev.y[i] +
                                          prev.z[i] * prev.z[i]));
    return relative ? alpha * a_min : 0.0;
  }
  template <class M, class F, class N>
  void walk(const tree::Node& grp, std::vector<std::uint32_t>& stack, M&& multipole, F&& far,
            N&& near) const {
    walk(grp, relative_limit(grp), stack, multipole, far, near, [](std::uint32_t) {});
  }
  // The same with the relative criterion's limit given; `opened(k)` for each internal node
  // opened.
  template <class M, class F, class N, class O>
  void walk(const tree::Node& grp, double rel_limit, std::vector<std::uint32_t>& stack,
            M&& multipole, F&& far, N&& near, O&& opened) const {
    stack.assign(1, 0u);
    while (!stack.empty()) {
      const std::uint32_t k = stack.back();
      stack.pop_back();
      const tree::Node& nd = nodes[k];
      double r2 = 0;
      const std::array<double, 3> com{mo->cx[k], mo->cy[k], mo->cz[k]};
      for (int c = 0; c < 3; ++c) {
        const double d = std::max({0.0, grp.lo[c] - com[c], com[c] - grp.hi[c]});
        r2 += d * d;
      }
      const bool separated = tree::beyond_supports(nd, grp);
      const double l = size[k];
      bool accept = separated && l * l < theta * theta * r2;
      if (accept && relative)  // G M l^2 / r^4 <= alpha |a_old|  (Springel 2005, eq. 18)
        accept = G * mo->m[k] * l * l <= rel_limit * r2 * r2;
      if (accept) {
        multipole(k);
      } else if (nd.leaf()) {
        if (separated)
          far(nd, k);
        else
          near(nd, k);
      } else {
        opened(k);
        for (std::uint32_t c = nd.child + nd.nchild; c-- > nd.child;) stack.push_back(c);
      }
    }
  }
};

// The leaves within distance H of a box (the zeta pass's sources), in the walk's order;
// `opened(k)` for each internal node opened.
template <class F, class O>
void leaves_within(std::span<const tree::Node> nodes, const tree::Node& box, double H2,
                   std::vector<std::uint32_t>& stack, F&& leaf, O&& opened) {
  stack.assign(1, 0u);
  while (!stack.empty()) {
    const std::uint32_t k = stack.back();
    stack.pop_back();
    const tree::Node& nd = nodes[k];
    if (tree::box_gap2(nd, box) >= H2) continue;
    if (nd.leaf()) {
      leaf(nd, k);
    } else {
      opened(k);
      for (std::uint32_t c = nd.child + nd.nchild; c-- > nd.child;) stack.push_back(c);
    }
  }
}
template <class F>
void leaves_within(std::span<const tree::Node> nodes, const tree::Node& box, double H2,
                   std::vector<std::uint32_t>& stack, F&& leaf) {
  leaves_within(nodes, box, H2, stack, leaf, [](std::uint32_t) {});
}

// A node this rank holds for its moments only, opened by a walk (over MPI ranks the essential
// tree was not complete: a defect, said loudly after the parallel loop).
struct PrunedOpened {
  std::atomic<std::int64_t> node{-1};
  void check(const tree::Node& nd, std::uint32_t k) {
    if (nd.pruned()) node.store(k, std::memory_order_relaxed);
  }
  void raise() const {
    if (const std::int64_t k = node.load(); k >= 0)
      throw std::logic_error("gravity: a walk opened node " + std::to_string(k) +
                             ", which this rank holds for its moments only (over MPI ranks "
                             "the locally essential tree lacks it)");
  }
};

double group_softening_max(const Inputs& in, const tree::Node& grp) {
  double H_max = 0;  // pairs beyond H_i add nothing to zeta_i
  for (std::uint32_t i = grp.first; i < grp.last; ++i) H_max = std::max(H_max, in.H[i]);
  return H_max;
}

// The zeta pass of the grad-h terms: for every group, the leaves within its largest
// softening support, then z_i = zeta_i / Omega_i for its particles.
template <SofteningKind S>
void zeta_pass(const Inputs& in, std::span<const tree::Node> nodes,
               std::span<const tree::Node> groups, std::span<double> zo_out) {
  const ConstVec3Span x = in.x;
  const auto ng = static_cast<std::int64_t>(groups.size());
  PrunedOpened pruned;
#pragma omp parallel
  {
    std::vector<double> sx, sy, sz, sm, v, cx, cy, cz, cm;
    std::vector<std::uint32_t> sid, stack, idx, cid;
#pragma omp for schedule(dynamic, 4)
    for (std::int64_t gg = 0; gg < ng; ++gg) {
      const tree::Node& grp = groups[static_cast<std::size_t>(gg)];
      const double H_max = group_softening_max(in, grp);
      sx.clear(), sy.clear(), sz.clear(), sm.clear(), sid.clear();
      leaves_within(nodes, grp, H_max * H_max, stack, [&](const tree::Node& nd, std::uint32_t k) {
        pruned.check(nd, k);
        sx.insert(sx.end(), x.x.data() + nd.first, x.x.data() + nd.last);
        sy.insert(sy.end(), x.y.data() + nd.first, x.y.data() + nd.last);
        sz.insert(sz.end(), x.z.data() + nd.first, x.z.data() + nd.last);
        sm.insert(sm.end(), in.mass.data() + nd.first, in.mass.data() + nd.last);
        for (std::uint32_t j = nd.first; j < nd.last; ++j) sid.push_back(j);
      });
      const std::size_t nc = sx.size();
      if (v.size() < nc) {
        v.resize(nc + nc / 4);
        idx.resize(nc + nc / 4 + tree::compact_slack);
        for (auto* a : {&cx, &cy, &cz, &cm}) a->resize(nc + nc / 4);
        cid.resize(nc + nc / 4);
      }
      for (std::uint32_t i = grp.first; i < grp.last; ++i) {
        // Only the pairs within H_i contribute: keep those (about the neighbour number).
        const double xi = x.x[i], yi = x.y[i], zi = x.z[i], H2 = in.H[i] * in.H[i];
        double* __restrict vv = v.data();
        SPH_GRAVITY_SIMD_PLAIN
        for (std::size_t k = 0; k < nc; ++k) {
          const double dx = xi - sx[k], dy = yi - sy[k], dz = zi - sz[k];
          vv[k] = dx * dx + dy * dy + dz * dz - H2;
        }
        const std::size_t m = tree::compact_between(vv, nc, -2.0 * H2 - 1.0, 0.0, idx.data());
        for (std::size_t k = 0; k < m; ++k) {
          const std::uint32_t j = idx[k];
          cx[k] = sx[j], cy[k] = sy[j], cz[k] = sz[j], cm[k] = sm[j], cid[k] = sid[j];
        }
        const double s = sum_dphi_dH<S>(xi, yi, zi, in.H[i], i, cx.data(), cy.data(), cz.data(),
                                        cm.data(), cid.data(), m);
        zo_out[i] = zeta_over_omega(in.H[i], s, in.gh->density[i], in.gh->omega[i]);
      }
    }
  }
  pruned.raise();
}

template <SofteningKind S, PairSoftening P, class C>
GravityResult tree_sums(const Inputs& in, const Opening& open, std::span<const tree::Node> groups,
                        double G, Vec3Span acc, std::span<double> phi_out) {
  GravityResult res;
  const ConstVec3Span x = in.x;
  const Sinks p = in.sinks();
  const Moments& mo = *open.mo;
  std::uint64_t n_near = 0, n_far = 0, n_multi = 0, n_soft = 0;
  const auto ng = static_cast<std::int64_t>(groups.size());
  PrunedOpened pruned;
#pragma omp parallel reduction(+ : n_near, n_far, n_multi, n_soft)
  {
    Sources src;
    NearScratch near;
    PointSources far;
    Multipoles mp;
    std::vector<std::uint32_t> stack;
#pragma omp for schedule(dynamic, 4)
    for (std::int64_t gg = 0; gg < ng; ++gg) {
      const tree::Node& grp = groups[static_cast<std::size_t>(gg)];
      if (!tree::any_marked(grp, in.active)) continue;
      src.clear();
      far.clear();
      mp.clear();
      open.walk(
          grp, stack, [&](std::uint32_t k) { mp.add(mo, k); },
          [&](const tree::Node& nd, std::uint32_t k) {
            pruned.check(nd, k);
            far.add(p, nd.first, nd.last);
          },
          [&](const tree::Node& nd, std::uint32_t k) {
            pruned.check(nd, k);
            src.add(p, nd.first, nd.last, with_grad_h<C>);
          });
      std::uint64_t sinks = 0;
      for (std::uint32_t i = grp.first; i < grp.last; ++i) {
        if (!in.is_active(i)) continue;
        ++sinks;
        double ax = 0, ay = 0, az = 0, phi = 0;
        n_soft += sum_particle_pairs<S, P, C>(p, i, src, near, far, ax, ay, az, phi);
        sum_multipoles(x.x[i], x.y[i], x.z[i], mp, ax, ay, az, phi);
        acc.x[i] = G * ax;
        acc.y[i] = G * ay;
        acc.z[i] = G * az;
        phi_out[i] = G * phi;
      }
      n_near += sinks * src.size();
      n_far += sinks * far.size();
      n_multi += sinks * mp.size();
    }
  }
  pruned.raise();
  res.particle_interactions = n_near + n_far;
  res.near_interactions = n_near;
  res.softened_interactions = n_soft;
  res.multipole_interactions = n_multi;
  return res;
}

}  // namespace

TreeWalk::TreeWalk(ConstVec3Span position, std::span<const double> mass, std::span<const double> h,
                   const GravityConfig& config, ConstVec3Span previous_acc,
                   const GradHTerms& grad_h)
    : position_(position),
      mass_(mass),
      config_(config),
      previous_acc_(previous_acc),
      grad_h_(grad_h) {
  detail::check_sizes(position.x.size(), mass, h, config, previous_acc, grad_h);
  supports_ = std::make_unique<detail::Supports>(config, h, grad_h, position.x.size());
}

TreeWalk::~TreeWalk() = default;

detail::Inputs TreeWalk::inputs(std::span<const std::uint8_t> active) const {
  return supports_->inputs(position_, mass_, grad_h_, active);
}

std::span<const double> TreeWalk::reach() const {
  return supports_->grad_h ? std::span<const double>(supports_->reach) : supports_->H;
}

bool TreeWalk::grad_h() const {
  return supports_->grad_h;
}

std::span<double> TreeWalk::zeta_over_omega() {
  return supports_->zo;
}

std::vector<tree::Node> TreeWalk::split_groups(std::vector<tree::Node> groups) const {
  return tree::split_mixed_groups(std::move(groups), position_, reach(), 1.0,
                                  config_.group_split_ratio);
}

std::vector<Probe> TreeWalk::probes(std::span<const tree::Node> clusters,
                                    std::span<const std::uint8_t> active) const {
  const Inputs in = inputs(active);
  const Opening open(WalkTree{}, config_, previous_acc_);
  std::vector<Probe> out;
  out.reserve(clusters.size());
  for (const tree::Node& c : clusters)
    out.push_back(Probe{c, open.relative_limit(c),
                        supports_->grad_h ? group_softening_max(in, c) : 0.0,
                        tree::any_marked(c, active)});
  return out;
}

std::vector<std::uint8_t> probe_walks(const WalkTree& t, const GravityConfig& config, bool relative,
                                      std::span<const Probe> probes,
                                      std::span<const std::uint8_t> watched,
                                      std::vector<std::uint8_t>* touched) {
  Opening open(t, config, ConstVec3Span{});
  open.relative = relative && config.relative_alpha > 0;
  const std::size_t nn = t.nodes.size();
  std::vector<std::uint8_t> marks(nn, 0);
  if (touched) touched->assign(probes.size(), 0);
  const auto np = static_cast<std::int64_t>(probes.size());
#pragma omp parallel
  {
    std::vector<std::uint8_t> mine(nn, 0);
    std::vector<std::uint32_t> stack;
    bool hit = false;
    auto mark = [&](std::uint32_t k, std::uint8_t bits) {
      mine[k] |= bits;
      hit = hit || (!watched.empty() && watched[k] != 0);
    };
    auto opened = [&](std::uint32_t k) { mark(k, probe_opened); };
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t q = 0; q < np; ++q) {
      const Probe& pr = probes[static_cast<std::size_t>(q)];
      hit = false;
      if (pr.zeta_reach > 0)
        leaves_within(
            t.nodes, pr.box, pr.zeta_reach * pr.zeta_reach, stack,
            [&](const tree::Node&, std::uint32_t k) { mark(k, probe_near); }, opened);
      if (pr.active)
        open.walk(
            pr.box, pr.relative_limit, stack, [](std::uint32_t) {},
            [&](const tree::Node&, std::uint32_t k) { mark(k, probe_summed); },
            [&](const tree::Node&, std::uint32_t k) { mark(k, probe_summed | probe_near); },
            opened);
      if (touched && hit) (*touched)[static_cast<std::size_t>(q)] = 1;
    }
#pragma omp critical(probe_marks)
    for (std::size_t k = 0; k < nn; ++k) marks[k] |= mine[k];
  }
  return marks;
}

double TreeWalk::zeta(const WalkTree& t, std::span<const tree::Node> groups) {
  if (!supports_->grad_h) return 0.0;
  const double t0 = now();
  const Inputs in = inputs({});
  detail::with_solver(in, config_, [&]<SofteningKind S, PairSoftening, class>() {
    zeta_pass<S>(in, t.nodes, groups, supports_->zo);
  });
  return now() - t0;
}

GravityResult TreeWalk::walk(const WalkTree& t, std::span<const tree::Node> groups,
                             std::span<const std::uint8_t> active, Vec3Span acc,
                             std::span<double> pot) const {
  const std::size_t n = position_.x.size();
  detail::check_outputs(n, acc, pot);
  if (!active.empty() && active.size() != n)
    throw std::invalid_argument("gravity: the active mask must have one entry per particle");
  const double t0 = now();
  const Inputs in = inputs(active);
  const Opening open(t, config_, previous_acc_);
  const detail::PotentialOut out(pot, n);
  GravityResult res =
      detail::with_solver(in, config_, [&]<SofteningKind S, PairSoftening P, class C>() {
        return tree_sums<S, P, C>(in, open, groups, config_.G, acc, out.phi);
      });
  res.potential_energy = detail::potential_energy(in, out.phi);
  res.seconds_walk = now() - t0;
  return res;
}

}  // namespace sph::gravity
