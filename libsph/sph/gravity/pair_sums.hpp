#pragma once
// The particle-particle sums of the gravity solvers (internal to sph/gravity; gravity.cpp's
// tree and fmm share them): softened and Newtonian pairs, the split of a near list between
// the two, the grad-h terms' zeta, and the mutual cell-pair sums of the fmm
// (mutual_pairs.hpp). Conventions (signs, softening, grad-h terms) are gravity.hpp's.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "sph/gravity/gravity.hpp"
#include "sph/gravity/softening.hpp"
#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/tree/compact.hpp"

// gcc vectorises the pair loops below under `omp simd`. clang 14 vectorises the plain
// Newtonian and multipole sums (SPH_GRAVITY_SIMD: without the pragma it may not reorder their
// reductions, and the walk ran 3x slower than gcc's), but not the softened ones (they select
// between polynomial branches; it warns that it did not), so those get no pragma with clang.
#if defined(__clang__)
#define SPH_GRAVITY_SIMD _Pragma("omp simd reduction(+ : bx, by, bz, bp)")
#define SPH_GRAVITY_SIMD_NEAR
#define SPH_GRAVITY_SIMD_SUM
#define SPH_GRAVITY_SIMD_PLAIN
#else
#define SPH_GRAVITY_SIMD _Pragma("omp simd reduction(+ : bx, by, bz, bp)")
#define SPH_GRAVITY_SIMD_NEAR _Pragma("omp simd reduction(+ : bx, by, bz, bp, cx, cy, cz)")
#define SPH_GRAVITY_SIMD_SUM _Pragma("omp simd reduction(+ : sum)")
#define SPH_GRAVITY_SIMD_PLAIN _Pragma("omp simd")
#endif

namespace sph::gravity::pairs {

template <SofteningKind S>
SPH_SOFTENING_INLINE PairTerms soften(double r, double H) {
  if constexpr (S == SofteningKind::cubic_spline)
    return cubic_spline_softening(r, H);
  else
    return wendland_c2_softening(r, H);  // also the shape of fixed softening
}

template <SofteningKind S>
SPH_SOFTENING_INLINE double soften_dH(double r, double H) {
  if constexpr (S == SofteningKind::cubic_spline)
    return cubic_spline_softening_dH(r, H);
  else
    return wendland_c2_softening_dH(r, H);
}

template <PairSoftening P>
SPH_SOFTENING_INLINE double pair_support(double Hi, double Hj) {
  if constexpr (P == PairSoftening::max)
    return std::max(Hi, Hj);
  else
    return 0.5 * (Hi + Hj);
}

/// Tag for "no grad-h terms"; otherwise the grad-h template parameter is the density loop's
/// kernel tag (kernel_shapes.hpp, 3D).
struct NoGradH {};
template <class C>
inline constexpr bool with_grad_h = !std::is_same_v<C, NoGradH>;

// Per-particle data of the softened sums: positions, masses, softening supports H, the reach
// R (H, or max(H, Hw) with the grad-h terms: beyond max(R_i, R_j) a pair is Newtonian and has
// no grad-h term), and for the grad-h terms the density kernel's supports Hw = gamma_K h and
// z = zeta / Omega.
struct Sinks {
  const double *x, *y, *z, *m, *H, *R, *Hw, *zo;
};

// Sources of one group within the reach of its box (the near list): a contiguous copy
// (structure of arrays). Most of its pairs are still beyond both supports (the box is larger
// than one particle's sphere), so each sink splits it (split_near below).
struct Sources {
  std::vector<double> x, y, z, m, H, R, Hw, zo;
  std::vector<std::uint32_t> id;
  void clear() {
    for (auto* v : {&x, &y, &z, &m, &H, &R, &Hw, &zo}) v->clear();
    id.clear();
  }
  std::size_t size() const { return x.size(); }
  // Particles [first, last) (a leaf: contiguous in the particle arrays).
  void add(const Sinks& p, std::uint32_t first, std::uint32_t last, bool grad_h) {
    auto append = [&](std::vector<double>& to, const double* from) {
      to.insert(to.end(), from + first, from + last);
    };
    append(x, p.x), append(y, p.y), append(z, p.z), append(m, p.m), append(H, p.H);
    append(R, p.R);
    if (grad_h) append(Hw, p.Hw), append(zo, p.zo);
    for (std::uint32_t j = first; j < last; ++j) id.push_back(j);
  }
  // The entries of `from` listed in idx[0..count).
  void gather(const Sources& from, const std::uint32_t* idx, std::size_t count, bool grad_h) {
    auto take = [&](std::vector<double>& to, const std::vector<double>& f) {
      to.resize(count);
      for (std::size_t k = 0; k < count; ++k) to[k] = f[idx[k]];
    };
    take(x, from.x), take(y, from.y), take(z, from.z), take(m, from.m), take(H, from.H);
    if (grad_h) take(Hw, from.Hw), take(zo, from.zo);
    id.resize(count);
    for (std::size_t k = 0; k < count; ++k) id[k] = from.id[idx[k]];
  }
};

// Newtonian sources (the far list: opened by theta only, every pair beyond both supports).
struct PointSources {
  std::vector<double> x, y, z, m;
  void clear() { x.clear(), y.clear(), z.clear(), m.clear(); }
  std::size_t size() const { return x.size(); }
  void add(const Sinks& p, std::uint32_t first, std::uint32_t last) {
    x.insert(x.end(), p.x + first, p.x + last);
    y.insert(y.end(), p.y + first, p.y + last);
    z.insert(z.end(), p.z + first, p.z + last);
    m.insert(m.end(), p.m + first, p.m + last);
  }
};

// Softened sum over a contiguous source list for sink i (without G), with the grad-h pair
// terms when C is a kernel. The self pair (id == i) is masked with selects, not branches, so
// that the loop vectorises.
template <SofteningKind S, PairSoftening P, class C>
inline void sum_near(const Sinks& p, std::uint32_t i, const double* __restrict sx,
                     const double* __restrict sy, const double* __restrict sz,
                     const double* __restrict sm, const double* __restrict sH,
                     const double* __restrict sHw, const double* __restrict szo,
                     const std::uint32_t* __restrict sid, std::size_t n, double& ax, double& ay,
                     double& az, double& phi) {
  const double xi = p.x[i], yi = p.y[i], zi = p.z[i], Hi = p.H[i];
  double bx = 0, by = 0, bz = 0, bp = 0, cx = 0, cy = 0, cz = 0;
  // grad-h: grad_i W(r, h) = C_K H^-4 f'(r/H) (x_i - x_j)/r (3D), H = gamma_K h.
  double iHwi = 0, cWi = 0, zoi = 0;
  if constexpr (with_grad_h<C>) {
    iHwi = 1.0 / p.Hw[i];
    cWi = C::norm * kernels::detail::ipow<4>(iHwi);
    zoi = p.zo[i];
  }
  SPH_GRAVITY_SIMD_NEAR
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = xi - sx[k], dy = yi - sy[k], dz = zi - sz[k];
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    double f, ph;
    if constexpr (P == PairSoftening::average) {
      const PairTerms ti = soften<S>(r, Hi), tj = soften<S>(r, sH[k]);
      f = 0.5 * (ti.f + tj.f);
      ph = 0.5 * (ti.phi + tj.phi);
    } else {
      const PairTerms t = soften<S>(r, pair_support<P>(Hi, sH[k]));
      f = t.f;
      ph = t.phi;
    }
    const bool other = sid[k] != i;
    const double fw = other ? sm[k] * f : 0.0;
    const double pw = other ? sm[k] * ph : 0.0;
    bx -= fw * dx;
    by -= fw * dy;
    bz -= fw * dz;
    bp += pw;
    if constexpr (with_grad_h<C>) {
      const double iHwj = 1.0 / sHw[k];
      const double Fi = cWi * C::df(r * iHwi);
      const double Fj = C::norm * kernels::detail::ipow<4>(iHwj) * C::df(r * iHwj);
      const double w = (other && r > 0) ? sm[k] * (zoi * Fi + szo[k] * Fj) / r : 0.0;
      cx += w * dx;
      cy += w * dy;
      cz += w * dz;
    }
  }
  // a_i += -1/2 sum_j m_j [z_i grad_i W(h_i) + z_j grad_i W(h_j)]   (gravity.hpp)
  ax += bx - 0.5 * cx, ay += by - 0.5 * cy, az += bz - 0.5 * cz, phi += bp;
}

// Newtonian sum over point sources (without G); the sink is never among them.
inline void sum_far(double xi, double yi, double zi, const PointSources& s, double& ax, double& ay,
                    double& az, double& phi) {
  const std::size_t n = s.size();
  const double *sx = s.x.data(), *sy = s.y.data(), *sz = s.z.data(), *sm = s.m.data();
  double bx = 0, by = 0, bz = 0, bp = 0;
  SPH_GRAVITY_SIMD
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = xi - sx[k], dy = yi - sy[k], dz = zi - sz[k];
    const double ir = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz);
    const double mir = sm[k] * ir;
    const double mir3 = mir * ir * ir;
    bx -= mir3 * dx;
    by -= mir3 * dy;
    bz -= mir3 * dz;
    bp -= mir;
  }
  ax += bx, ay += by, az += bz, phi += bp;
}

// Per-thread scratch of split_near.
struct NearScratch {
  std::vector<double> v;
  std::vector<std::uint32_t> idx;
  Sources inside;
  void reserve(std::size_t n) {
    if (v.size() < n) {
      v.resize(n + n / 4);
      idx.resize(n + n / 4 + tree::compact_slack);
    }
  }
};

// Sink i against a group's near list: pairs beyond max(R_i, R_j) are summed as Newtonian here
// (one vectorised pass, which also marks the others), the rest (about the kernel's neighbour
// number, a fraction of the list) are compacted into w.inside for the softened sum. The sink
// itself always goes to the softened sum, which masks it.
inline std::size_t split_near(const Sinks& p, std::uint32_t i, const Sources& src, NearScratch& w,
                              double& ax, double& ay, double& az, double& phi) {
  const std::size_t n = src.size();
  w.reserve(n);
  const double xi = p.x[i], yi = p.y[i], zi = p.z[i], Ri = p.R[i];
  const double *sx = src.x.data(), *sy = src.y.data(), *sz = src.z.data(), *sm = src.m.data(),
               *sR = src.R.data();
  const std::uint32_t* sid = src.id.data();
  double* __restrict v = w.v.data();
  double bx = 0, by = 0, bz = 0, bp = 0;
  SPH_GRAVITY_SIMD
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = xi - sx[k], dy = yi - sy[k], dz = zi - sz[k];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double R = std::max(Ri, sR[k]);
    const bool inside = r2 < R * R || sid[k] == i;
    v[k] = inside ? -1.0 : 1.0;
    const double ir = 1.0 / std::sqrt(r2);
    const double mir = inside ? 0.0 : sm[k] * ir;
    const double mir3 = inside ? 0.0 : sm[k] * ir * ir * ir;
    bx -= mir3 * dx;
    by -= mir3 * dy;
    bz -= mir3 * dz;
    bp -= mir;
  }
  ax += bx, ay += by, az += bz, phi += bp;
  return tree::compact_between(v, n, -2.0, 0.0, w.idx.data());
}

// Sink i against its near list (split into Newtonian and softened pairs, with the grad-h
// terms) and its far list, the particle-particle part of both tree and fmm; returns the
// number of softened pairs.
template <SofteningKind S, PairSoftening P, class C>
inline std::size_t sum_particle_pairs(const Sinks& p, std::uint32_t i, const Sources& src,
                                      NearScratch& near, const PointSources& far, double& ax,
                                      double& ay, double& az, double& phi) {
  const std::size_t m_in = split_near(p, i, src, near, ax, ay, az, phi);
  const Sources& in = near.inside;
  near.inside.gather(src, near.idx.data(), m_in, with_grad_h<C>);
  sum_near<S, P, C>(p, i, in.x.data(), in.y.data(), in.z.data(), in.m.data(), in.H.data(),
                    in.Hw.data(), in.zo.data(), in.id.data(), m_in, ax, ay, az, phi);
  sum_far(p.x[i], p.y[i], p.z[i], far, ax, ay, az, phi);
  return m_in;
}

// sum_{j != i} m_j d phi(r_ij, H_i)/dH_i over a contiguous source list (zero beyond H_i).
template <SofteningKind S>
inline double sum_dphi_dH(double xi, double yi, double zi, double Hi, std::uint32_t i,
                          const double* __restrict sx, const double* __restrict sy,
                          const double* __restrict sz, const double* __restrict sm,
                          const std::uint32_t* __restrict sid, std::size_t n) {
  double sum = 0;
  SPH_GRAVITY_SIMD_SUM
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = xi - sx[k], dy = yi - sy[k], dz = zi - sz[k];
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double d = soften_dH<S>(r, Hi);
    sum += sid[k] != i ? sm[k] * d : 0.0;
  }
  return sum;
}

// z_i = zeta_i / Omega_i from the sum above: zeta_i = (dh_i/drho_i) sum_j m_j dphi/dh_i with
// dh/drho = -h/(3 rho) and dphi/dh = (H/h) dphi/dH, i.e. zeta_i = -H_i/(3 rho_i) sum (dphi/dH).
inline double zeta_over_omega(double Hi, double sum_dphi_dH, double rho, double omega) {
  return -Hi / (3.0 * rho) * sum_dphi_dH / omega;
}

}  // namespace sph::gravity::pairs
