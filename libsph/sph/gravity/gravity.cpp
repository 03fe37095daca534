#include "sph/gravity/gravity.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/gravity/softening.hpp"
#include "sph/tree/octree.hpp"

// gcc vectorises the pair loops below under `omp simd`; clang 14 cannot (selects between
// polynomial branches) and warns that it did not, so it gets no pragma.
#if defined(__clang__)
#define SPH_GRAVITY_SIMD
#else
#define SPH_GRAVITY_SIMD _Pragma("omp simd reduction(+ : bx, by, bz, bp)")
#endif

namespace sph::gravity {
namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

template <SofteningKind K>
inline PairTerms soften(double r, double H) {
  if constexpr (K == SofteningKind::cubic_spline)
    return cubic_spline_softening(r, H);
  else
    return wendland_c2_softening(r, H);  // also the shape of fixed softening
}

template <PairSoftening P>
inline double pair_support(double Hi, double Hj) {
  if constexpr (P == PairSoftening::max)
    return std::max(Hi, Hj);
  else
    return 0.5 * (Hi + Hj);
}

// Softened sum over a contiguous source list for one sink (without G). The self pair
// (id == i) is masked with selects, not branches, so that the loop vectorises.
struct Sources {
  std::vector<double> x, y, z, m, H;
  std::vector<std::uint32_t> id;
  void clear() {
    x.clear(), y.clear(), z.clear(), m.clear(), H.clear(), id.clear();
  }
  std::size_t size() const { return x.size(); }
};

template <SofteningKind K, PairSoftening P>
inline void sum_particles(double xi, double yi, double zi, double Hi, std::uint32_t i,
                          const double* __restrict sx, const double* __restrict sy,
                          const double* __restrict sz, const double* __restrict sm,
                          const double* __restrict sH, const std::uint32_t* __restrict sid,
                          std::size_t n, double& ax, double& ay, double& az, double& phi) {
  double bx = 0, by = 0, bz = 0, bp = 0;
SPH_GRAVITY_SIMD
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = xi - sx[k], dy = yi - sy[k], dz = zi - sz[k];
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    const PairTerms t = soften<K>(r, pair_support<P>(Hi, sH[k]));
    const bool other = sid[k] != i;
    const double fw = other ? sm[k] * t.f : 0.0;
    const double pw = other ? sm[k] * t.phi : 0.0;
    bx -= fw * dx;
    by -= fw * dy;
    bz -= fw * dz;
    bp += pw;
  }
  ax += bx, ay += by, az += bz, phi += bp;
}

// Multipole moments of the accepted nodes, packed per group for a contiguous loop.
struct Multipoles {
  std::vector<double> x, y, z, m, qxx, qxy, qxz, qyy, qyz, qzz;
  void clear() {
    for (auto* v : {&x, &y, &z, &m, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz}) v->clear();
  }
  std::size_t size() const { return x.size(); }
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

struct Moments {
  std::vector<double> m, cx, cy, cz, qxx, qxy, qxz, qyy, qyz, qzz;
  void resize(std::size_t n) {
    for (auto* v : {&m, &cx, &cy, &cz, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz}) v->assign(n, 0.0);
  }
};

// Mass, centre of mass and traceless quadrupole of every node: leaves from their particles,
// parents from their children by the parallel-axis theorem,
//   Q_parent = sum_c [Q_c + M_c (3 d d - |d|^2 I)],  d = com_c - com_parent.
Moments node_moments(const tree::Octree& t, ConstVec3Span x, std::span<const double> mass) {
  const auto& nodes = t.nodes();
  Moments mo;
  mo.resize(nodes.size());
  auto add_point = [&](std::size_t k, double m, double dx, double dy, double dz) {
    const double r2 = dx * dx + dy * dy + dz * dz;
    mo.qxx[k] += m * (3 * dx * dx - r2);
    mo.qyy[k] += m * (3 * dy * dy - r2);
    mo.qzz[k] += m * (3 * dz * dz - r2);
    mo.qxy[k] += m * 3 * dx * dy;
    mo.qxz[k] += m * 3 * dx * dz;
    mo.qyz[k] += m * 3 * dy * dz;
  };
  const auto& leaves = t.leaves();
  const auto nl = static_cast<std::int64_t>(leaves.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t l = 0; l < nl; ++l) {
    const std::size_t k = leaves[static_cast<std::size_t>(l)];
    const tree::Node& nd = nodes[k];
    double M = 0, sx = 0, sy = 0, sz = 0;
    for (std::uint32_t i = nd.first; i < nd.last; ++i) {
      M += mass[i];
      sx += mass[i] * x.x[i];
      sy += mass[i] * x.y[i];
      sz += mass[i] * x.z[i];
    }
    const double iM = M > 0 ? 1.0 / M : 0.0;
    // Massless nodes sit at their box centre (they contribute nothing).
    mo.m[k] = M;
    mo.cx[k] = M > 0 ? sx * iM : 0.5 * (nd.lo[0] + nd.hi[0]);
    mo.cy[k] = M > 0 ? sy * iM : 0.5 * (nd.lo[1] + nd.hi[1]);
    mo.cz[k] = M > 0 ? sz * iM : 0.5 * (nd.lo[2] + nd.hi[2]);
    for (std::uint32_t i = nd.first; i < nd.last; ++i)
      add_point(k, mass[i], x.x[i] - mo.cx[k], x.y[i] - mo.cy[k], x.z[i] - mo.cz[k]);
  }
  for (std::size_t k = nodes.size(); k-- > 0;) {
    const tree::Node& nd = nodes[k];
    if (nd.leaf()) continue;
    double M = 0, sx = 0, sy = 0, sz = 0;
    for (std::uint32_t c = nd.child; c < nd.child + nd.nchild; ++c) {
      M += mo.m[c];
      sx += mo.m[c] * mo.cx[c];
      sy += mo.m[c] * mo.cy[c];
      sz += mo.m[c] * mo.cz[c];
    }
    mo.m[k] = M;
    mo.cx[k] = M > 0 ? sx / M : 0.5 * (nd.lo[0] + nd.hi[0]);
    mo.cy[k] = M > 0 ? sy / M : 0.5 * (nd.lo[1] + nd.hi[1]);
    mo.cz[k] = M > 0 ? sz / M : 0.5 * (nd.lo[2] + nd.hi[2]);
    for (std::uint32_t c = nd.child; c < nd.child + nd.nchild; ++c) {
      mo.qxx[k] += mo.qxx[c];
      mo.qxy[k] += mo.qxy[c];
      mo.qxz[k] += mo.qxz[c];
      mo.qyy[k] += mo.qyy[c];
      mo.qyz[k] += mo.qyz[c];
      mo.qzz[k] += mo.qzz[c];
      add_point(k, mo.m[c], mo.cx[c] - mo.cx[k], mo.cy[c] - mo.cy[k], mo.cz[c] - mo.cz[k]);
    }
  }
  return mo;
}

void check_sizes(std::size_t n, std::span<const double> mass, std::span<const double> h,
                 const GravityConfig& cfg, Vec3Span acc, std::span<double> pot,
                 ConstVec3Span prev) {
  auto bad = [](const std::string& what, std::size_t got, std::size_t n_) {
    throw InputError("gravity", what + ": " + std::to_string(got) + " values for " +
                                    std::to_string(n_) + " particles");
  };
  if (mass.size() != n) bad("mass", mass.size(), n);
  if (cfg.softening != SofteningKind::fixed && h.size() != n) bad("smoothing_length", h.size(), n);
  if (acc.x.size() != n || acc.y.size() != n || acc.z.size() != n)
    bad("acceleration", acc.x.size(), n);
  if (!pot.empty() && pot.size() != n) bad("potential", pot.size(), n);
  if (!prev.x.empty() && (prev.x.size() != n || prev.y.size() != n || prev.z.size() != n))
    bad("previous acceleration", prev.x.size(), n);
  if (cfg.mode == GravityMode::tree && !(cfg.theta > 0))
    throw InputError("gravity", "opening angle theta = " + std::to_string(cfg.theta) +
                                    " must be positive");
  if (cfg.softening == SofteningKind::fixed && !(cfg.epsilon >= 0))
    throw InputError("gravity", "softening epsilon = " + std::to_string(cfg.epsilon) +
                                    " must be non-negative");
  if (!(cfg.relative_alpha >= 0))
    throw InputError("gravity", "relative opening criterion alpha = " +
                                    std::to_string(cfg.relative_alpha) + " must be >= 0");
}

template <SofteningKind K, PairSoftening P>
GravityResult direct(ConstVec3Span x, std::span<const double> mass, std::span<const double> Hs,
                     double G, Vec3Span acc, std::span<double> pot) {
  GravityResult res;
  const std::size_t n = x.x.size();
  std::vector<std::uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  const double t0 = now();
  double energy = 0;
  const auto sn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : energy)
  for (std::int64_t ii = 0; ii < sn; ++ii) {
    const auto i = static_cast<std::uint32_t>(ii);
    double ax = 0, ay = 0, az = 0, phi = 0;
    sum_particles<K, P>(x.x[i], x.y[i], x.z[i], Hs[i], i, x.x.data(), x.y.data(), x.z.data(),
                        mass.data(), Hs.data(), ids.data(), n, ax, ay, az, phi);
    acc.x[i] = G * ax;
    acc.y[i] = G * ay;
    acc.z[i] = G * az;
    if (!pot.empty()) pot[i] = G * phi;
    energy += 0.5 * mass[i] * G * phi;
  }
  res.seconds_walk = now() - t0;
  res.potential_energy = energy;
  res.particle_interactions = static_cast<std::uint64_t>(n) * (n > 0 ? n - 1 : 0);
  return res;
}

template <SofteningKind K, PairSoftening P>
GravityResult tree_gravity(ConstVec3Span x, std::span<const double> mass,
                           std::span<const double> Hs, const GravityConfig& cfg, Vec3Span acc,
                           std::span<double> pot, ConstVec3Span prev) {
  GravityResult res;
  const std::size_t n = x.x.size();
  if (n == 0) return res;
  double t0 = now();
  tree::Octree t;
  t.build(x, Hs, 1.0, cfg.leaf_size);
  const Moments mo = node_moments(t, x, mass);
  const std::vector<tree::Node> groups = tree::group_nodes(t, cfg.group_size);
  res.seconds_tree = now() - t0;

  t0 = now();
  const auto& nodes = t.nodes();
  const double theta = cfg.theta, G = cfg.G;
  const bool relative = cfg.relative_alpha > 0 && !prev.x.empty();
  // Node sizes: longest side of the tight box.
  std::vector<double> size(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k)
    size[k] = std::max({nodes[k].hi[0] - nodes[k].lo[0], nodes[k].hi[1] - nodes[k].lo[1],
                        nodes[k].hi[2] - nodes[k].lo[2]});
  double energy = 0;
  std::uint64_t n_direct = 0, n_multi = 0;
  const auto ng = static_cast<std::int64_t>(groups.size());
#pragma omp parallel reduction(+ : energy, n_direct, n_multi)
  {
    Sources src;
    Multipoles mp;
    std::vector<std::uint32_t> stack;
#pragma omp for schedule(dynamic, 4)
    for (std::int64_t gg = 0; gg < ng; ++gg) {
      const tree::Node& grp = groups[static_cast<std::size_t>(gg)];
      double a_min = std::numeric_limits<double>::infinity();
      if (relative)
        for (std::uint32_t i = grp.first; i < grp.last; ++i)
          a_min = std::min(a_min, std::sqrt(prev.x[i] * prev.x[i] + prev.y[i] * prev.y[i] +
                                            prev.z[i] * prev.z[i]));
      const double rel_limit = relative ? cfg.relative_alpha * a_min : 0.0;
      src.clear();
      mp.clear();
      stack.assign(1, 0u);
      while (!stack.empty()) {
        const std::uint32_t k = stack.back();
        stack.pop_back();
        const tree::Node& nd = nodes[k];
        double gap2 = 0, r2 = 0;
        const std::array<double, 3> com{mo.cx[k], mo.cy[k], mo.cz[k]};
        for (int c = 0; c < 3; ++c) {
          const double gap = std::max({0.0, nd.lo[c] - grp.hi[c], grp.lo[c] - nd.hi[c]});
          gap2 += gap * gap;
          const double d = std::max({0.0, grp.lo[c] - com[c], com[c] - grp.hi[c]});
          r2 += d * d;
        }
        const double hs = std::max(nd.h_max, grp.h_max);
        const double l = size[k];
        bool accept = gap2 > 0 && gap2 >= hs * hs && l * l < theta * theta * r2;
        if (accept && relative)  // G M l^2 / r^4 <= alpha |a_old|  (Springel 2005, eq. 18)
          accept = G * mo.m[k] * l * l <= rel_limit * r2 * r2;
        if (accept) {
          mp.x.push_back(com[0]);
          mp.y.push_back(com[1]);
          mp.z.push_back(com[2]);
          mp.m.push_back(mo.m[k]);
          mp.qxx.push_back(mo.qxx[k]);
          mp.qxy.push_back(mo.qxy[k]);
          mp.qxz.push_back(mo.qxz[k]);
          mp.qyy.push_back(mo.qyy[k]);
          mp.qyz.push_back(mo.qyz[k]);
          mp.qzz.push_back(mo.qzz[k]);
        } else if (nd.leaf()) {
          for (std::uint32_t j = nd.first; j < nd.last; ++j) {
            src.x.push_back(x.x[j]);
            src.y.push_back(x.y[j]);
            src.z.push_back(x.z[j]);
            src.m.push_back(mass[j]);
            src.H.push_back(Hs[j]);
            src.id.push_back(j);
          }
        } else {
          for (std::uint32_t c = nd.child + nd.nchild; c-- > nd.child;) stack.push_back(c);
        }
      }
      for (std::uint32_t i = grp.first; i < grp.last; ++i) {
        double ax = 0, ay = 0, az = 0, phi = 0;
        sum_particles<K, P>(x.x[i], x.y[i], x.z[i], Hs[i], i, src.x.data(), src.y.data(),
                            src.z.data(), src.m.data(), src.H.data(), src.id.data(), src.size(),
                            ax, ay, az, phi);
        sum_multipoles(x.x[i], x.y[i], x.z[i], mp, ax, ay, az, phi);
        acc.x[i] = G * ax;
        acc.y[i] = G * ay;
        acc.z[i] = G * az;
        if (!pot.empty()) pot[i] = G * phi;
        energy += 0.5 * mass[i] * G * phi;
      }
      n_direct += static_cast<std::uint64_t>(grp.count()) * src.size();
      n_multi += static_cast<std::uint64_t>(grp.count()) * mp.size();
    }
  }
  res.seconds_walk = now() - t0;
  res.potential_energy = energy;
  res.particle_interactions = n_direct;
  res.multipole_interactions = n_multi;
  return res;
}

template <SofteningKind K, PairSoftening P>
GravityResult dispatch_mode(ConstVec3Span x, std::span<const double> mass,
                            std::span<const double> Hs, const GravityConfig& cfg, Vec3Span acc,
                            std::span<double> pot, ConstVec3Span prev) {
  if (cfg.mode == GravityMode::direct) return direct<K, P>(x, mass, Hs, cfg.G, acc, pot);
  return tree_gravity<K, P>(x, mass, Hs, cfg, acc, pot, prev);
}

template <SofteningKind K>
GravityResult dispatch_pair(ConstVec3Span x, std::span<const double> mass,
                            std::span<const double> Hs, const GravityConfig& cfg, Vec3Span acc,
                            std::span<double> pot, ConstVec3Span prev) {
  if (cfg.pair == PairSoftening::max)
    return dispatch_mode<K, PairSoftening::max>(x, mass, Hs, cfg, acc, pot, prev);
  return dispatch_mode<K, PairSoftening::mean>(x, mass, Hs, cfg, acc, pot, prev);
}

double support_of(const GravityConfig& cfg, double h) {
  switch (cfg.softening) {
    case SofteningKind::fixed: return 3.0 * cfg.epsilon;
    case SofteningKind::cubic_spline: return gamma_cubic_spline * h;
    case SofteningKind::wendland_c2: return gamma_wendland_c2 * h;
  }
  return 0.0;
}

}  // namespace

GravityResult compute_gravity(ConstVec3Span position, std::span<const double> mass,
                              std::span<const double> h, const GravityConfig& config,
                              Vec3Span acc_out, std::span<double> potential_out,
                              ConstVec3Span previous_acc) {
  const std::size_t n = position.x.size();
  check_sizes(n, mass, h, config, acc_out, potential_out, previous_acc);
  // Softening supports H_i, one array so that the inner loops read them contiguously.
  std::vector<double> Hs(n);
  for (std::size_t i = 0; i < n; ++i)
    Hs[i] = support_of(config, config.softening == SofteningKind::fixed ? 0.0 : h[i]);
  if (config.softening == SofteningKind::cubic_spline)
    return dispatch_pair<SofteningKind::cubic_spline>(position, mass, Hs, config, acc_out,
                                                      potential_out, previous_acc);
  return dispatch_pair<SofteningKind::wendland_c2>(position, mass, Hs, config, acc_out,
                                                   potential_out, previous_acc);
}

double plummer_equivalent_softening(const GravityConfig& config, double h) {
  switch (config.softening) {
    case SofteningKind::fixed: return config.epsilon;
    case SofteningKind::cubic_spline: return support_of(config, h) / 2.8;
    case SofteningKind::wendland_c2: return support_of(config, h) / 3.0;
  }
  return 0.0;
}

double gravity_time_step(ConstVec3Span acc, std::span<const double> h,
                         const GravityConfig& config, double eta) {
  const std::size_t n = acc.x.size();
  if (config.softening != SofteningKind::fixed && h.size() != n)
    throw InputError("gravity time step", "smoothing_length: " + std::to_string(h.size()) +
                                              " values for " + std::to_string(n) + " particles");
  double dt = std::numeric_limits<double>::infinity();
  const auto sn = static_cast<std::int64_t>(n);
#pragma omp parallel for reduction(min : dt)
  for (std::int64_t ii = 0; ii < sn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const double a = std::sqrt(acc.x[i] * acc.x[i] + acc.y[i] * acc.y[i] + acc.z[i] * acc.z[i]);
    const double eps =
        plummer_equivalent_softening(config, config.softening == SofteningKind::fixed ? 0.0 : h[i]);
    if (a > 0) dt = std::min(dt, std::sqrt(2.0 * eta * eps / a));
  }
  return dt;
}

}  // namespace sph::gravity
