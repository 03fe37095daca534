#include "sph/physics/hydro/density.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/kernels/kernel_eval.hpp"
#include "sph/physics/hydro/interface.hpp"
#include "sph/physics/hydro/prediction.hpp"
#include "sph/tree/compact.hpp"

namespace sph::physics {
namespace {

// The tree is searched with H inflated by this factor so that the Newton iteration can grow
// h by up to 25% without a new walk (a particle whose h grows further is walked again).
constexpr double search_margin = 1.1;
constexpr int max_newton_iterations = 50;

// gcc vectorises the candidate loops below under `omp simd` (the kernels' polynomial branches
// become masked selects); clang 14 cannot and warns, so the kernel sums get no pragma with it
// (as in gravity/). The loops without kernel branches (separations, counts) it vectorises:
// SPH_DENSITY_SIMD_PLAIN keeps the pragma for both compilers.
#if defined(__clang__)
#define SPH_DENSITY_SIMD(...)
#else
#define SPH_DENSITY_SIMD(...) _Pragma(#__VA_ARGS__)
#endif
#define SPH_DENSITY_SIMD_PLAIN(...) _Pragma(#__VA_ARGS__)

// Per-thread work arrays. A group's candidates are gathered once into contiguous arrays
// (structure of arrays, SWIFT/SPH-EXA style) so that the per-particle distance loop streams
// and vectorises; each particle then keeps the candidates within its search radius, in
// candidate (ascending) order, with r computed once: every Newton iteration only evaluates
// the kernel polynomial over that short list.
struct Work {
  std::vector<std::uint32_t> cand_idx, stack;
  std::vector<double> gx, gy, gz, gm;    // group candidates
  std::vector<std::int64_t> gmat;        // their materials (interface estimate only)
  std::vector<double> tr2;               // r^2 to each group candidate (per i)
  std::vector<double> r, m, dx, dy, dz;  // kept candidates of particle i
  std::vector<std::int64_t> mat;
  std::vector<double> wf, wg;       // interface: m_j f and m_j (d f + q f') per kept
  std::vector<double> key;          //   1 for a foreign neighbour, -1 otherwise
  std::vector<std::uint32_t> fidx;  //   the foreign ones' positions in the kept list
  std::vector<std::uint32_t> j;
  void reserve_group(std::size_t c) {
    for (auto* v : {&gx, &gy, &gz, &gm, &tr2, &r, &m, &dx, &dy, &dz}) v->resize(c);
    gmat.resize(c);
    mat.resize(c);
    wf.resize(c);
    wg.resize(c);
    key.resize(c);
    fidx.resize(c + tree::compact_slack);
    j.resize(c + tree::compact_slack);
  }
};

// Interface estimate (interface.hpp): per thread, the particles met with a neighbour of another
// material, their same-material sums S_i and dS_i/dh_i, and their foreign neighbours j with
// m_j W_ij(h_i) and m_j dW_ij/dh_i.
struct InterfaceBuffer {
  struct Segment {
    std::uint32_t i;
    std::size_t first, count;
    double same_sum, same_dh;
  };
  std::vector<Segment> segments;
  std::vector<std::uint32_t> j;
  std::vector<double> mw, mdw;
  void clear() {
    segments.clear();
    j.clear();
    mw.clear();
    mdw.clear();
  }
};

// What the interface estimate keeps from call to call (capacity only, so that a step does not
// allocate): one buffer per OpenMP thread and the sweeps' arrays. One per calling thread.
struct InterfaceScratch {
  std::vector<InterfaceBuffer> buffers;
  std::vector<double> warm, old_rho, inv_rho, next;
};
InterfaceScratch& interface_scratch() {
  static thread_local InterfaceScratch s;
  return s;
}

template <class K, int Dim>
struct DensitySolver {
  ConstVec3Span x, v;
  std::span<const double> m;
  std::span<double> h, rho, omega, div_v, curl_v;
  std::span<std::int64_t> n_ngb;
  const tree::Boundary& boundary;
  const scene::HydroConfig& cfg;
  std::span<const std::int64_t> mat;  // interface estimate only (else empty)
  std::span<double> drho;             // continuity estimate only: d rho/dt (else empty)
  bool fixed = false;                 // h given (fixed_h, or from rho with continuity)
  // Continuity with steps (compute_density): each particle's step, half-step velocity and
  // density at its step's beginning (else empty).
  std::span<const double> step_length = {};
  ConstVec3Span vh = {};
  std::span<const double> rho_begin = {};

  // R_i = sum_j m_j v_ij . grad_i W_ij(h_i) with the half-step velocities at the step's
  // middle, x_ij - (dt/2) v_ij: the rate that carries rho over the step as x is carried
  // (staged, core/fields.hpp). A pair that the middle brings inside H but the end does not
  // is missed; the kernel vanishes there.
  double midpoint_rate(std::uint32_t i, const Work& w, std::size_t nc, double H, double dt) const {
    const double H_inv = 1.0 / H;
    const double cD = K::norm * kernels::detail::ipow<Dim + 1>(H_inv);
    const double half = 0.5 * dt;
    const double vxi = vh.x[i], vyi = vh.y[i], vzi = vh.z[i];
    double sum = 0;
    for (std::size_t k = 0; k < nc; ++k) {
      const std::uint32_t j = w.j[k];
      if (j == i) continue;
      const double vx = vxi - vh.x[j], vy = vyi - vh.y[j], vz = vzi - vh.z[j];
      const double dx = w.dx[k] - half * vx, dy = w.dy[k] - half * vy, dz = w.dz[k] - half * vz;
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (!(r < H) || r == 0) continue;
      sum += w.m[k] * cD * K::df(r * H_inv) / r * (vx * dx + vy * dy + vz * dz);
    }
    return sum;
  }

  // sum_j m_j f(q_j) and sum_j m_j (d f + q f') over the kept list at smoothing length hh;
  // rho = C H^-d sum m f and d rho/dh = -C H^-d / h sum m (d f + q f') (kernel_eval.hpp).
  static void sums(const Work& w, std::size_t nc, double hh, double& rho_sum, double& drho_dh) {
    const double h_inv = 1.0 / hh;
    const double H_inv = h_inv * (1.0 / K::gamma);
    const double c = K::norm * kernels::detail::ipow<Dim>(H_inv);
    const double* r = w.r.data();
    const double* mm = w.m.data();
    double sf = 0, sg = 0;
    SPH_DENSITY_SIMD(omp simd reduction(+ : sf, sg))
    for (std::size_t k = 0; k < nc; ++k) {
      const double q = r[k] * H_inv;
      const double f = K::f(q), df = K::df(q);
      sf += mm[k] * f;
      sg += mm[k] * (Dim * f + q * df);
    }
    rho_sum = c * sf;
    drho_dh = -c * h_inv * sg;
  }

  // Returns false if h_i would need a search radius beyond `search_radius`.
  bool solve(std::uint32_t i, Work& w, std::size_t nc, double search_radius,
             std::size_t& iterations, std::size_t& pairs, std::size_t& clamped,
             std::size_t& omega_floored, InterfaceBuffer* ib) {
    const double mi = m[i];
    double hi = h[i];
    double rho_sum = 0, drho_dh = 0;
    bool converged = fixed;
    std::size_t it = 0;
    const double h_lo = std::max(cfg.h_min, 0.0), h_hi = cfg.h_max;
    bool at_bound = false;
    while (!converged && it < max_newton_iterations) {
      ++it;
      sums(w, nc, hi, rho_sum, drho_dh);
      const double rho_h = mi * std::pow(cfg.eta / hi, Dim);
      const double f = rho_sum - rho_h;
      const double df = drho_dh + Dim * rho_h / hi;
      double h_new;
      if (df > 0 && rho_sum > 0) {
        h_new = hi - f / df;
      } else {
        // Newton's slope is unusable (too few neighbours): step h toward eta (m/rho)^(1/d).
        h_new = rho_sum > 0 ? cfg.eta * std::pow(mi / rho_sum, 1.0 / Dim) : 2.0 * hi;
      }
      h_new = std::clamp(h_new, 0.5 * hi, 2.0 * hi);  // keep each step within a factor 2
      at_bound = false;
      if (h_new <= h_lo) {
        h_new = h_lo;
        at_bound = true;
      }
      if (h_new >= h_hi) {
        h_new = h_hi;
        at_bound = true;
      }
      converged = std::abs(h_new - hi) <= cfg.h_tolerance * hi || (at_bound && h_new == hi);
      hi = h_new;
      if (K::gamma * hi > search_radius) {
        h[i] = hi;
        iterations = std::max(iterations, it);
        return false;
      }
    }
    h[i] = hi;
    iterations = std::max(iterations, it);
    if (at_bound) ++clamped;
    // Final sums at the converged h, with div v and curl v (Monaghan 1992, eq. 4.x forms:
    // div v_i = -1/(Omega rho) sum m_j v_ij . grad W_ij).
    const double H = K::gamma * hi;
    const double h_inv = 1.0 / hi;
    const double H_inv = h_inv * (1.0 / K::gamma);
    const double cW = K::norm * kernels::detail::ipow<Dim>(H_inv);
    const double vxi = v.x[i], vyi = v.y[i], vzi = v.z[i];
    double sf = 0, sg = 0, div = 0, cx = 0, cy = 0, cz = 0;
    std::int64_t count = 0;
    const double *wr = w.r.data(), *wm = w.m.data(), *wdx = w.dx.data(), *wdy = w.dy.data(),
                 *wdz = w.dz.data();
    const std::uint32_t* wj = w.j.data();
    const double *vx_ = v.x.data(), *vy_ = v.y.data(), *vz_ = v.z.data();
    // Interface estimate: does i have a neighbour of another material (a cheap test)? If so,
    // the loop below also keeps each candidate's m_j f and m_j (d f + q f') and the
    // same-material sums (interface.hpp).
    const std::int64_t mati = ib ? mat[i] : 0;
    const std::int64_t* wmat = ib ? w.mat.data() : nullptr;
    std::int64_t foreign = 0;
    if (ib) {
      SPH_DENSITY_SIMD_PLAIN(omp simd reduction(+ : foreign))
      for (std::size_t k = 0; k < nc; ++k) foreign += (wr[k] < H && wmat[k] != mati) ? 1 : 0;
    }
    double same = 0, same_g = 0;
    double* wf = w.wf.data();
    double* wg = w.wg.data();
    double* wkey = w.key.data();
    // Masked rather than skipped (r >= H contributes nothing; i itself, r = 0, adds to rho
    // but not to the velocity derivatives), so that the loop vectorises.
    auto final_sums = [&](auto keep_tag) {
      constexpr bool Keep = decltype(keep_tag)::value;
      SPH_DENSITY_SIMD(omp simd reduction(+ : sf, sg, div, cx, cy, cz, count, same, same_g))
      for (std::size_t k = 0; k < nc; ++k) {
        const double r = wr[k];
        const bool in = r < H;
        count += in ? 1 : 0;
        const double q = r * H_inv;
        const double f = K::f(q), dfq = K::df(q);
        const double mj = in ? wm[k] : 0.0;
        sf += mj * f;
        sg += mj * (Dim * f + q * dfq);
        if constexpr (Keep) {
          const bool other = wmat[k] != mati;
          wf[k] = mj * f;
          wg[k] = mj * (Dim * f + q * dfq);
          same += other ? 0.0 : wf[k];
          same_g += other ? 0.0 : wg[k];
          wkey[k] = (in && other) ? 1.0 : -1.0;
        }
        const std::uint32_t j = wj[k];
        // grad_i W = dW/dr r_ij / r, dW/dr = C H^-(d+1) f'
        const double fr = r > 0 ? mj * dfq / r : 0.0;
        const double vx = vxi - vx_[j], vy = vyi - vy_[j], vz = vzi - vz_[j];
        div += fr * (vx * wdx[k] + vy * wdy[k] + vz * wdz[k]);
        cx += fr * (vy * wdz[k] - vz * wdy[k]);
        cy += fr * (vz * wdx[k] - vx * wdz[k]);
        cz += fr * (vx * wdy[k] - vy * wdx[k]);
      }
    };
    if (foreign > 0)
      final_sums(std::true_type{});
    else
      final_sums(std::false_type{});
    const double cD = cW * H_inv;  // dW/dr = cD f'
    div *= cD;
    cx *= cD;
    cy *= cD;
    cz *= cD;
    const double rs = drho.empty() ? cW * sf : rho[i], dr = -cW * h_inv * sg;
    pairs += static_cast<std::size_t>(count);
    rho[i] = rs;
    const double om = fixed ? 1.0 : 1.0 + hi / (Dim * rs) * dr;
    // Omega can approach zero or go negative for pathological neighbour sets; the force
    // then divides by it, so it is bounded (as Phantom guards its grad-h term). The force is
    // then not the exact gradient of the density sum: counted, and reported by the run.
    const bool omega_ok = om > 0.2 && std::isfinite(om);
    omega[i] = omega_ok ? om : 1.0;
    omega_floored += omega_ok ? 0 : 1;
    const double norm = 1.0 / (omega[i] * rs);
    div_v[i] = -norm * div;
    curl_v[i] = norm * std::sqrt(cx * cx + cy * cy + cz * cz);
    n_ngb[i] = count;
    // Continuity: d rho_i/dt = sum_j m_j v_ij . grad_i W_ij = -rho_i div v_i (Omega = 1).
    if (!drho.empty()) {
      const double dt = step_length.empty() ? 0.0 : step_length[i];
      if (dt > 0) {
        const double R = midpoint_rate(i, w, nc, H, dt);
        drho[i] = R;
        rho[i] = rho_begin[i] * std::exp(dt * R / rho_begin[i]);
      } else {
        drho[i] = div;
      }
    }
    if (foreign > 0) {
      // The foreign neighbours, in candidate order.
      const std::size_t first = ib->j.size(), count_f = static_cast<std::size_t>(foreign);
      ib->segments.push_back({i, first, count_f, cW * same, -cW * h_inv * same_g});
      ib->j.resize(first + count_f);
      ib->mw.resize(first + count_f);
      ib->mdw.resize(first + count_f);
      std::uint32_t* oj = ib->j.data() + first;
      double* omw = ib->mw.data() + first;
      double* omdw = ib->mdw.data() + first;
      const double cg = -cW * h_inv;
      std::uint32_t* fi = w.fidx.data();
      const std::size_t mf = tree::compact_between(wkey, nc, 0.0, 2.0, fi);
      for (std::size_t t = 0; t < mf; ++t) {
        const std::uint32_t k = fi[t];
        oj[t] = wj[k];
        omw[t] = cW * wf[k];
        omdw[t] = cg * wg[k];
      }
    }
    return true;
  }
};

// The interface densities rho_i = S_i / (1 - F_i), F_i = sum_foreign m_j W_ij / rho_j, by Jacobi
// sweeps (interface.hpp), then their grad-h terms
// Omega_i = 1 + h_i/(d rho_i) d rho_i/dh_i with d rho_i/dh_i = (dS_i/dh + rho_i dF_i/dh)/(1 - F_i)
// at fixed foreign densities. `buffers` hold what the final sums of the standard solve
// collected.
// Over ranks (`sync`): the halos' entries of the sweeps' densities are their owners', the
// stopping test takes the largest change of every rank.
void interface_sweeps(std::span<double> rho, std::span<double> omega, std::span<const double> h,
                      int dim, bool fixed_h, InterfaceScratch& scratch, DensityStats& stats,
                      const HaloSync* sync = nullptr) {
  std::vector<InterfaceBuffer>& buffers = scratch.buffers;
  // All segments in particle order (each particle has at most one): the sweeps and their sums
  // then do not depend on which thread collected what.
  struct Ref {
    const InterfaceBuffer* b;
    std::size_t s;
  };
  std::vector<Ref> refs;
  for (const InterfaceBuffer& b : buffers)
    for (std::size_t s = 0; s < b.segments.size(); ++s) refs.push_back({&b, s});
  std::sort(refs.begin(), refs.end(),
            [](const Ref& a, const Ref& b) { return a.b->segments[a.s].i < b.b->segments[b.s].i; });
  const auto m = static_cast<std::int64_t>(refs.size());
  stats.interface_particles = refs.size();
  if (sync ? sync->max(static_cast<double>(m)) == 0 : m == 0) return;
  // Start: the standard densities, and for interface particles the density the field held on
  // entry (last step's interface density, or the initial conditions') when it is a plausible
  // one: the fixed point is the same, found in fewer sweeps.
  std::vector<double>& old_rho = scratch.old_rho;
  std::vector<double>& inv = scratch.inv_rho;  // 1 / old_rho: one division per particle
  std::vector<double>& next = scratch.next;
  old_rho.assign(rho.begin(), rho.end());
  next.resize(refs.size());
  std::size_t pairs = 0;
  for (const Ref& ref : refs) {
    const std::uint32_t i = ref.b->segments[ref.s].i;
    const double w = scratch.warm[i];
    if (std::isfinite(w) && w > 0.5 * rho[i] && w < 2.0 * rho[i]) old_rho[i] = w;
    pairs += ref.b->segments[ref.s].count;
  }
  if (sync) sync->refresh(old_rho, 1);
  inv.resize(old_rho.size());
  for (std::size_t i = 0; i < inv.size(); ++i) inv[i] = 1.0 / old_rho[i];
  // Parallel only where a sweep is worth a fork (tens of microseconds).
  const bool parallel = pairs > 200000;
  std::size_t floored = 0;
  for (int sweep = 1; sweep <= interface_max_sweeps; ++sweep) {
    double change = 0;
    floored = 0;
#pragma omp parallel for if (parallel) schedule(static) reduction(max : change) \
    reduction(+ : floored)
    for (std::int64_t t = 0; t < m; ++t) {
      const Ref& ref = refs[static_cast<std::size_t>(t)];
      const InterfaceBuffer::Segment& seg = ref.b->segments[ref.s];
      const std::uint32_t* jj = ref.b->j.data() + seg.first;
      const double* mw = ref.b->mw.data() + seg.first;
      double F = 0;
      for (std::size_t k = 0; k < seg.count; ++k) F += mw[k] * inv[jj[k]];
      bool hit = false;
      const double r = interface_density(seg.same_sum, F, hit);
      floored += hit ? 1 : 0;
      next[static_cast<std::size_t>(t)] = r;
      change = std::max(change, std::abs(r * inv[seg.i] - 1));
    }
    for (std::size_t t = 0; t < refs.size(); ++t) {
      const std::uint32_t i = refs[t].b->segments[refs[t].s].i;
      old_rho[i] = next[t];
      inv[i] = 1.0 / next[t];
    }
    if (sync) {
      sync->refresh(old_rho, 1);
      for (std::size_t i = 0; i < inv.size(); ++i) inv[i] = 1.0 / old_rho[i];
      change = sync->max(change);
    }
    stats.interface_sweeps = static_cast<std::size_t>(sweep);
    stats.interface_change = change;
    if (change < interface_sweep_tolerance) break;
  }
  stats.interface_floored = floored;
  std::size_t omega_floored = 0;
#pragma omp parallel for if (parallel) schedule(static) reduction(+ : omega_floored)
  for (std::int64_t t = 0; t < m; ++t) {
    const Ref& ref = refs[static_cast<std::size_t>(t)];
    const InterfaceBuffer::Segment& seg = ref.b->segments[ref.s];
    const std::uint32_t i = seg.i;
    rho[i] = old_rho[i];
    if (fixed_h) continue;  // Omega = 1, as for the standard estimate
    const std::uint32_t* jj = ref.b->j.data() + seg.first;
    const double* mw = ref.b->mw.data() + seg.first;
    const double* mdw = ref.b->mdw.data() + seg.first;
    double F = 0, dF = 0;
    for (std::size_t k = 0; k < seg.count; ++k) {
      F += mw[k] * inv[jj[k]];
      dF += mdw[k] * inv[jj[k]];
    }
    const double left = std::max(1.0 - F, interface_min_fraction);
    const double drho_dh = (seg.same_dh + rho[i] * dF) / left;
    const double om = 1.0 + h[i] / (dim * rho[i]) * drho_dh;
    const bool omega_ok = om > 0.2 && std::isfinite(om);
    omega[i] = omega_ok ? om : 1.0;
    omega_floored += omega_ok ? 0 : 1;
  }
  stats.interface_omega_floored = omega_floored;
}

template <class K, int Dim>
DensityStats run(Particles& p, tree::NeighbourSearch& search, const scene::HydroConfig& cfg,
                 std::span<const std::uint8_t> active, std::span<const double> step_length,
                 bool defer_interface) {
  const std::size_t n = p.size();
  const Particles& cp = p;
  const bool interface = cfg.density_estimate == scene::DensityEstimate::interface;
  const bool continuity = cfg.density_estimate == scene::DensityEstimate::continuity;
  DensitySolver<K, Dim> solver{
      cp.vec(Field::position),
      cp.vec(Field::velocity),
      cp.real(Field::mass),
      p.real(Field::smoothing_length),
      p.real(Field::density),
      p.real(Field::grad_h),
      p.real(Field::velocity_divergence),
      p.real(Field::velocity_curl),
      p.integer(Field::neighbour_count),
      search.boundary(),
      cfg,
      interface ? cp.integer(Field::material_id) : std::span<const std::int64_t>{},
      continuity ? p.real(Field::density_rate) : std::span<double>{},
      cfg.fixed_h || continuity};
  const bool staged = continuity && !step_length.empty();
  if (staged) {
    solver.step_length = step_length;
    solver.vh = cp.vec(Field::velocity_half);
    solver.rho_begin = cp.real(Field::density_half);
  }
  // h_i = eta (m_i/rho_i)^(1/d) from the evolved density, before the search is built on it.
  if (continuity) smoothing_length_from_density(p, cfg.eta, Dim, cfg.h_min, cfg.h_max, active);
  InterfaceScratch& scratch = interface_scratch();
  if (interface) {
    scratch.buffers.resize(static_cast<std::size_t>(omp_get_max_threads()));
    for (InterfaceBuffer& b : scratch.buffers) b.clear();
    const auto rho_in = cp.real(Field::density);
    scratch.warm.assign(rho_in.begin(), rho_in.end());
  }
  DensityStats stats;
  // Only the active particles are solved (all without a mask); a group is walked only if it
  // holds one.
  std::vector<std::uint8_t> pending(n, 1);
  if (!active.empty()) pending.assign(active.begin(), active.end());
  const double factor = solver.fixed ? K::gamma : K::gamma * search_margin;
  search.build(solver.x, cp.real(Field::smoothing_length), factor);
  std::vector<std::uint32_t> groups;
  groups.reserve(search.group_count());
  for (std::size_t g = 0; g < search.group_count(); ++g)
    if (tree::any_marked(search.group(g), active)) groups.push_back(static_cast<std::uint32_t>(g));
  const tree::Boundary& b = solver.boundary;
  const bool px = b.periodic[0], py = b.periodic[1], pz = b.periodic[2];
  const double Lx = b.length[0], Ly = b.length[1], Lz = b.length[2];

  while (!groups.empty()) {
    ++stats.passes;
    if (stats.passes > 1) search.update_support(cp.real(Field::smoothing_length), factor);
    std::size_t max_it = 0, pairs = 0, clamped = 0, omega_floored = 0;
    const auto ng = static_cast<std::int64_t>(groups.size());
#pragma omp parallel reduction(max : max_it) reduction(+ : pairs, clamped, omega_floored)
    {
      Work w;
      InterfaceBuffer* ib =
          interface ? &scratch.buffers[static_cast<std::size_t>(omp_get_thread_num())] : nullptr;
#pragma omp for schedule(dynamic, 4)
      for (std::int64_t kk = 0; kk < ng; ++kk) {
        const std::uint32_t g = groups[static_cast<std::size_t>(kk)];
        search.candidates(g, tree::NeighbourMode::gather, w.cand_idx, w.stack);
        const std::size_t nc_all = w.cand_idx.size();
        if (w.gx.size() < nc_all) w.reserve_group(nc_all + nc_all / 4);
        for (std::size_t k = 0; k < nc_all; ++k) {
          const std::uint32_t j = w.cand_idx[k];
          w.gx[k] = solver.x.x[j];
          w.gy[k] = solver.x.y[j];
          w.gz[k] = solver.x.z[j];
          w.gm[k] = solver.m[j];
        }
        if (interface)
          for (std::size_t k = 0; k < nc_all; ++k) w.gmat[k] = solver.mat[w.cand_idx[k]];
        const tree::Node& node = search.group(g);
        for (std::uint32_t i = node.first; i < node.last; ++i) {
          if (!pending[i]) continue;
          const double search_radius = factor * solver.h[i];
          const double sr2 = search_radius * search_radius;
          const double xi = solver.x.x[i], yi = solver.x.y[i], zi = solver.x.z[i];
          // Separations (minimum image, as Boundary::min_image) to every group candidate.
          double* tr2 = w.tr2.data();
          const double *gx = w.gx.data(), *gy = w.gy.data(), *gz = w.gz.data();
          SPH_DENSITY_SIMD_PLAIN(omp simd)
          for (std::size_t k = 0; k < nc_all; ++k) {
            double dx = xi - gx[k], dy = yi - gy[k], dz = zi - gz[k];
            dx = tree::wrap_separation(dx, px, Lx);
            dy = tree::wrap_separation(dy, py, Ly);
            dz = tree::wrap_separation(dz, pz, Lz);
            tr2[k] = dx * dx + dy * dy + dz * dz;
          }
          // Keep those within the search radius, in candidate order.
          const std::size_t nc = tree::compact_between(tr2, nc_all, -1.0, sr2, w.j.data());
          for (std::size_t k = 0; k < nc; ++k) {
            const std::uint32_t kg = w.j[k];
            double dx = xi - gx[kg], dy = yi - gy[kg], dz = zi - gz[kg];
            dx = tree::wrap_separation(dx, px, Lx);
            dy = tree::wrap_separation(dy, py, Ly);
            dz = tree::wrap_separation(dz, pz, Lz);
            w.dx[k] = dx;
            w.dy[k] = dy;
            w.dz[k] = dz;
            w.r[k] = std::sqrt(tr2[kg]);
            w.m[k] = w.gm[kg];
            if (interface) w.mat[k] = w.gmat[kg];
            w.j[k] = w.cand_idx[kg];
          }
          if (solver.solve(i, w, nc, search_radius, max_it, pairs, clamped, omega_floored, ib))
            pending[i] = 0;
        }
      }
    }
    stats.max_iterations = std::max(stats.max_iterations, max_it);
    stats.pairs += pairs;
    stats.clamped += clamped;
    stats.omega_floored += omega_floored;
    // Groups that still hold a particle whose h outgrew its search radius are walked again.
    std::vector<std::uint32_t> again;
    for (std::uint32_t g : groups) {
      const tree::Node& node = search.group(g);
      for (std::uint32_t i = node.first; i < node.last; ++i)
        if (pending[i]) {
          again.push_back(g);
          break;
        }
    }
    groups.swap(again);
    if (stats.passes > 30 && !groups.empty()) {
      // h kept outgrowing its search radius for 30 walks (each allows a factor up to 2): the
      // particle has lost its neighbours. Stop loudly rather than leave its density stale.
      const tree::Node& node = search.group(groups.front());
      std::uint32_t i = node.first;
      while (i < node.last && !pending[i]) ++i;
      throw NumericalError(
          "smoothing length of particle ID " + std::to_string(p.integer(Field::particle_id)[i]) +
          " did not converge in 30 neighbour searches (h = " + std::to_string(solver.h[i]) +
          " m; set [hydro] h_max to bound isolated particles)");
    }
  }
  if (interface && !defer_interface)
    interface_sweeps(p.real(Field::density), p.real(Field::grad_h),
                     cp.real(Field::smoothing_length), Dim, cfg.fixed_h, scratch, stats);
  // The staged density is the step's result: h follows it (the next stages re-support the
  // search with it).
  if (staged) smoothing_length_from_density(p, cfg.eta, Dim, cfg.h_min, cfg.h_max, active);
  return stats;
}

}  // namespace

DensityStats compute_density(Particles& p, tree::NeighbourSearch& search,
                             const scene::HydroConfig& config, int dimension,
                             std::span<const std::uint8_t> active,
                             std::span<const double> step_length, bool defer_interface) {
  if (!active.empty() && active.size() != p.size())
    throw std::invalid_argument(
        "compute_density: the active mask must have one entry per particle");
  for (Field f : {Field::density, Field::grad_h, Field::velocity_divergence, Field::velocity_curl,
                  Field::neighbour_count})
    p.require(f);
  if (config.density_estimate == scene::DensityEstimate::continuity) p.require(Field::density_rate);
  if (config.density_estimate == scene::DensityEstimate::interface && !p.has(Field::material_id))
    throw InputError("[hydro] density_estimate = \"interface\"",
                     "needs the particles' material IDs");
  return kernels::with_kernel(config.kernel, dimension, [&](auto kernel) {
    using K = decltype(kernel);
    return run<K, K::dim>(p, search, config, active, step_length, defer_interface);
  });
}

void interface_sweeps_over_ranks(Particles& p, const scene::HydroConfig& config, int dimension,
                                 const HaloSync& sync, DensityStats& stats) {
  if (config.density_estimate != scene::DensityEstimate::interface) return;
  interface_sweeps(p.real(Field::density), p.real(Field::grad_h),
                   std::as_const(p).real(Field::smoothing_length), dimension, config.fixed_h,
                   interface_scratch(), stats, &sync);
}

}  // namespace sph::physics
