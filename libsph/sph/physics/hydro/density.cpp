#include "sph/physics/hydro/density.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/kernels/kernel_eval.hpp"

namespace sph::physics {
namespace {

// The tree is searched with H inflated by this factor so that the Newton iteration can grow
// h by up to 25% without a new walk (a particle whose h grows further is walked again).
constexpr double search_margin = 1.25;
constexpr int max_newton_iterations = 50;

struct Candidate {
  double r;
  double dx, dy, dz;
  std::uint32_t j;
};

template <class K, int Dim>
struct DensitySolver {
  ConstVec3Span x, v;
  std::span<const double> m;
  std::span<double> h, rho, omega, div_v, curl_v;
  std::span<std::int64_t> n_ngb;
  const tree::Boundary& boundary;
  const scene::HydroConfig& cfg;

  // Returns false if h_i would need a search radius beyond `search_radius`.
  bool solve(std::uint32_t i, const std::vector<Candidate>& cand, double search_radius,
             std::size_t& iterations, std::size_t& pairs, std::size_t& clamped) {
    const double mi = m[i];
    double hi = h[i];
    double rho_sum = 0, drho_dh = 0;
    auto sums = [&](double hh) {
      rho_sum = 0;
      drho_dh = 0;
      const double H = K::gamma * hh;
      for (const Candidate& c : cand) {
        if (c.r >= H) continue;
        const kernels::KernelValue w = kernels::kernel_eval<K>(c.r, hh);
        rho_sum += m[c.j] * w.W;
        drho_dh += m[c.j] * w.dWdh;
      }
    };
    bool converged = cfg.fixed_h;
    std::size_t it = 0;
    const double h_lo = std::max(cfg.h_min, 0.0), h_hi = cfg.h_max;
    bool at_bound = false;
    while (!converged && it < max_newton_iterations) {
      ++it;
      sums(hi);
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
    double rs = 0, dr = 0, div = 0, cx = 0, cy = 0, cz = 0;
    std::int64_t count = 0;
    for (const Candidate& c : cand) {
      if (c.r >= H) continue;
      ++count;
      const kernels::KernelValue w = kernels::kernel_eval<K>(c.r, hi);
      rs += m[c.j] * w.W;
      dr += m[c.j] * w.dWdh;
      if (c.r > 0) {
        const double f = m[c.j] * w.dWdr / c.r;  // grad_i W = dW/dr r_ij / r
        const double vx = v.x[i] - v.x[c.j], vy = v.y[i] - v.y[c.j], vz = v.z[i] - v.z[c.j];
        div += f * (vx * c.dx + vy * c.dy + vz * c.dz);
        cx += f * (vy * c.dz - vz * c.dy);
        cy += f * (vz * c.dx - vx * c.dz);
        cz += f * (vx * c.dy - vy * c.dx);
      }
    }
    pairs += static_cast<std::size_t>(count);
    rho[i] = rs;
    const double om = cfg.fixed_h ? 1.0 : 1.0 + hi / (Dim * rs) * dr;
    // Omega can approach zero or go negative for pathological neighbour sets; the force
    // then divides by it, so it is bounded (as Phantom guards its grad-h term).
    omega[i] = (om > 0.2 && std::isfinite(om)) ? om : 1.0;
    const double norm = 1.0 / (omega[i] * rs);
    div_v[i] = -norm * div;
    curl_v[i] = norm * std::sqrt(cx * cx + cy * cy + cz * cz);
    n_ngb[i] = count;
    return true;
  }
};

template <class K, int Dim>
DensityStats run(Particles& p, tree::NeighbourSearch& search, const scene::HydroConfig& cfg) {
  const std::size_t n = p.size();
  const Particles& cp = p;
  DensitySolver<K, Dim> solver{cp.vec(Field::position), cp.vec(Field::velocity),
                               cp.real(Field::mass),    p.real(Field::smoothing_length),
                               p.real(Field::density),  p.real(Field::grad_h),
                               p.real(Field::velocity_divergence),
                               p.real(Field::velocity_curl),
                               p.integer(Field::neighbour_count), search.boundary(), cfg};
  DensityStats stats;
  std::vector<std::uint8_t> pending(n, 1);
  const double factor = cfg.fixed_h ? K::gamma : K::gamma * search_margin;
  search.build(solver.x, cp.real(Field::smoothing_length), factor);
  std::vector<std::uint32_t> groups(search.group_count());
  for (std::size_t g = 0; g < groups.size(); ++g) groups[g] = static_cast<std::uint32_t>(g);

  while (!groups.empty()) {
    ++stats.passes;
    if (stats.passes > 1) search.update_support(cp.real(Field::smoothing_length), factor);
    std::size_t max_it = 0, pairs = 0, clamped = 0;
    const auto ng = static_cast<std::int64_t>(groups.size());
#pragma omp parallel reduction(max : max_it) reduction(+ : pairs, clamped)
    {
      std::vector<std::uint32_t> cand_idx, stack;
      std::vector<Candidate> cand;
#pragma omp for schedule(dynamic, 4)
      for (std::int64_t k = 0; k < ng; ++k) {
        const std::uint32_t g = groups[static_cast<std::size_t>(k)];
        search.candidates(g, tree::NeighbourMode::gather, cand_idx, stack);
        const tree::Node& node = search.group(g);
        for (std::uint32_t i = node.first; i < node.last; ++i) {
          if (!pending[i]) continue;
          const double search_radius = factor * solver.h[i];
          cand.clear();
          for (std::uint32_t j : cand_idx) {
            const double dx = solver.boundary.min_image(solver.x.x[i] - solver.x.x[j], 0);
            const double dy = solver.boundary.min_image(solver.x.y[i] - solver.x.y[j], 1);
            const double dz = solver.boundary.min_image(solver.x.z[i] - solver.x.z[j], 2);
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (r < search_radius) cand.push_back({r, dx, dy, dz, j});
          }
          if (solver.solve(i, cand, search_radius, max_it, pairs, clamped)) pending[i] = 0;
        }
      }
    }
    stats.max_iterations = std::max(stats.max_iterations, max_it);
    stats.pairs += pairs;
    stats.clamped += clamped;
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
    if (stats.passes > 30) break;  // h doubled 30 times: the caller's h_max check reports it
  }
  return stats;
}

}  // namespace

DensityStats compute_density(Particles& p, tree::NeighbourSearch& search,
                             const scene::HydroConfig& config, int dimension) {
  for (Field f : {Field::density, Field::grad_h, Field::velocity_divergence,
                  Field::velocity_curl, Field::neighbour_count})
    p.require(f);
  return kernels::with_kernel(config.kernel, dimension, [&](auto kernel) {
    using K = decltype(kernel);
    return run<K, K::dim>(p, search, config);
  });
}

}  // namespace sph::physics
