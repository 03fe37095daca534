#include "sph/physics/hydro/forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/kernels/kernel_eval.hpp"
#include "sph/physics/hydro/interface.hpp"
#include "sph/physics/hydro/pair_terms.hpp"
#include "sph/tree/compact.hpp"

// gcc vectorises the pair loops below under `omp simd`; clang 14 cannot (selects between
// polynomial branches) and warns, so it gets no pragma (as in gravity/).
#if defined(__clang__)
#define SPH_FORCE_SIMD(...)
#else
#define SPH_FORCE_SIMD(...) _Pragma(#__VA_ARGS__)
#endif
// The first pass (separations and pair supports, no kernel) clang vectorises too.
#define SPH_FORCE_SIMD_PLAIN(...) _Pragma(#__VA_ARGS__)

namespace sph::physics {
namespace {

// A group's candidates, gathered once into contiguous arrays (SWIFT/SPH-EXA style), one per
// quantity the pair terms read of j; and |r_ij| of one i's interacting candidates.
struct CandidateArrays {
  std::vector<double> x, y, z, vx, vy, vz, h, m, p_term, c, rho, balsara, H_inv, dW_norm, P, u;
  std::vector<double> r;
  void resize(std::size_t n) {
    for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &h, &m, &p_term, &c, &rho, &balsara, &H_inv,
                    &dW_norm, &P, &u, &r})
      a->resize(n);
  }
};

template <class K>
ForceStats run(Particles& p, tree::NeighbourSearch& search, const ForceConfig& cfg) {
  const std::size_t n = p.size();
  const Particles& cp = p;
  const auto x = cp.vec(Field::position);
  const auto v = cp.vec(Field::velocity);
  const auto m = cp.real(Field::mass);
  const auto h = cp.real(Field::smoothing_length);
  const auto rho = cp.real(Field::density);
  const auto P = cp.real(Field::pressure);
  const auto c = cp.real(Field::sound_speed);
  const auto omega = cp.real(Field::grad_h);
  const auto div_v = cp.real(Field::velocity_divergence);
  const auto curl_v = cp.real(Field::velocity_curl);
  const auto u = cp.real(Field::internal_energy);
  auto a = p.vec(Field::acceleration);
  auto du = p.real(Field::internal_energy_rate);
  auto vsig = p.real(Field::signal_velocity);
  const tree::Boundary& boundary = search.boundary();
  const std::span<const std::uint8_t> active = cfg.active;
  if (!active.empty() && active.size() != n)
    throw std::invalid_argument(
        "compute_hydro_forces: the active mask must have one entry per particle");

  // Per-particle factors, once: P/(Omega rho^2) and the Balsara switch.
  std::vector<double> p_term(n), balsara(n, 1.0);
  const bool use_balsara = cfg.viscosity && cfg.viscosity->balsara;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    p_term[i] = P[i] / (omega[i] * rho[i] * rho[i]);
    if (use_balsara) balsara[i] = balsara_factor(div_v[i], curl_v[i], c[i], h[i]);
  }
  const double alpha = cfg.viscosity ? cfg.viscosity->alpha : 0.0;
  const double beta = cfg.viscosity ? cfg.viscosity->beta : 0.0;
  const bool viscous = cfg.viscosity != nullptr;
  const double alpha_u = cfg.conductivity ? cfg.conductivity->alpha_u : 0.0;
  const bool conduct = cfg.conductivity != nullptr;
  // Interface estimate: pairs of different materials take the (P_i + P_j)/(rho_i rho_j) form
  // (interface.hpp); a particle without a neighbour of another material runs the standard loop.
  const bool interface = cfg.hydro->density_estimate == scene::DensityEstimate::interface;
  const std::span<const std::int64_t> mat =
      interface ? cp.integer(Field::material_id) : std::span<const std::int64_t>{};
  std::vector<double> rho_inv(interface ? n : 0);
#pragma omp parallel for schedule(static) if (interface)
  for (std::size_t i = 0; i < rho_inv.size(); ++i) rho_inv[i] = 1.0 / rho[i];

  search.update_support(h, K::gamma);
  const bool px = boundary.periodic[0], py = boundary.periodic[1], pz = boundary.periodic[2];
  const double Lx = boundary.length[0], Ly = boundary.length[1], Lz = boundary.length[2];
  // dW/dr(h) = norm H^-(d+1) f'(r/H), H = gamma h (kernel_eval.hpp): the h-dependent factors,
  // once per particle instead of once per pair.
  std::vector<double> H_inv(n), dW_norm(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    H_inv[i] = 1.0 / (K::gamma * h[i]);
    dW_norm[i] = K::norm * kernels::detail::ipow<K::dim + 1>(H_inv[i]);
  }
  std::size_t pairs = 0;
#pragma omp parallel reduction(+ : pairs)
  {
    // A group's candidates are gathered once into contiguous arrays (SWIFT/SPH-EXA style);
    // each i keeps those within max(H_i, H_j) (in candidate order) and runs the pair terms
    // over that short list in a loop the compiler vectorises.
    std::vector<std::uint32_t> cand, stack, keep;
    CandidateArrays G;
    std::vector<double> tr2;
    std::vector<std::int64_t> gmat;
    std::vector<double> grinv;
    const auto ng = static_cast<std::int64_t>(search.group_count());
#pragma omp for schedule(dynamic, 8)
    for (std::int64_t g = 0; g < ng; ++g) {
      const tree::Node& grp = search.group(static_cast<std::size_t>(g));
      if (!tree::any_marked(grp, active)) continue;
      search.candidates(static_cast<std::size_t>(g), tree::NeighbourMode::symmetric, cand, stack);
      const std::size_t nc = cand.size();
      if (tr2.size() < nc) {
        G.resize(nc + nc / 4);
        tr2.resize(nc + nc / 4);
        if (interface) {
          gmat.resize(nc + nc / 4);
          grinv.resize(nc + nc / 4);
        }
        keep.resize(nc + nc / 4 + tree::compact_slack);
      }
      double *gx = G.x.data(), *gy = G.y.data(), *gz = G.z.data(), *gvx = G.vx.data(),
             *gvy = G.vy.data(), *gvz = G.vz.data(), *gh = G.h.data(), *gm = G.m.data(),
             *gpt = G.p_term.data(), *gc = G.c.data(), *grho = G.rho.data(),
             *gbal = G.balsara.data(), *gHi = G.H_inv.data(), *gdW = G.dW_norm.data(),
             *gP = G.P.data(), *gu = G.u.data();
      for (std::size_t k = 0; k < nc; ++k) {
        const std::uint32_t j = cand[k];
        gx[k] = x.x[j];
        gy[k] = x.y[j];
        gz[k] = x.z[j];
        gvx[k] = v.x[j];
        gvy[k] = v.y[j];
        gvz[k] = v.z[j];
        gh[k] = h[j];
        gm[k] = m[j];
        gpt[k] = p_term[j];
        gc[k] = c[j];
        grho[k] = rho[j];
        gbal[k] = balsara[j];
        gHi[k] = H_inv[j];
        gdW[k] = dW_norm[j];
        if (conduct) {
          gP[k] = P[j];
          gu[k] = u[j];
        }
        if (interface) {
          gmat[k] = mat[j];
          grinv[k] = rho_inv[j];
        }
      }
      std::size_t local_pairs = 0;
      for (std::uint32_t i = grp.first; i < grp.last; ++i) {
        if (!active.empty() && !active[i]) continue;
        const double xi = x.x[i], yi = x.y[i], zi = x.z[i];
        const double Hi = K::gamma * h[i], Hi2 = Hi * Hi;
        // Pass 1: r^2 and the pair support max(H_i, H_j)^2 for every candidate.
        SPH_FORCE_SIMD_PLAIN(omp simd)
        for (std::size_t k = 0; k < nc; ++k) {
          double dx = xi - gx[k], dy = yi - gy[k], dz = zi - gz[k];
          dx = tree::wrap_separation(dx, px, Lx);
          dy = tree::wrap_separation(dy, py, Ly);
          dz = tree::wrap_separation(dz, pz, Lz);
          const double r2 = dx * dx + dy * dy + dz * dz;
          const double Hj = K::gamma * gh[k];
          const double Hmax2 = std::max(Hi2, Hj * Hj);
          // Interacting pairs keep r^2, the others (and i itself, r = 0) get -1.
          tr2[k] = (r2 < Hmax2 && r2 != 0) ? r2 : -1.0;
        }
        const std::size_t nk = tree::compact_between(
            tr2.data(), nc, 0.0, std::numeric_limits<double>::infinity(), keep.data());
        local_pairs += nk;
        // r apart: sqrt may set errno, a side effect that keeps gcc from vectorising a loop.
        double* rr = G.r.data();
        for (std::size_t t = 0; t < nk; ++t) rr[t] = std::sqrt(tr2[keep[t]]);
        // Pass 2: the pair terms over the interacting candidates.
        const double hi = h[i], vxi = v.x[i], vyi = v.y[i], vzi = v.z[i];
        const double pti = p_term[i], ci = c[i], rhoi = rho[i], bali = balsara[i];
        const double Hinv_i = H_inv[i], dWn_i = dW_norm[i], Pi = P[i], ui = u[i];
        const std::uint32_t* kp = keep.data();
        double ax = 0, ay = 0, az = 0, dudt = 0, vmax = 0;
        const std::int64_t mati = interface ? mat[i] : 0;
        const std::int64_t* gm_ = interface ? gmat.data() : nullptr;
        const double* gri = interface ? grinv.data() : nullptr;
        const double rhoi_inv = interface ? rho_inv[i] : 0.0;
        bool cross_any = false;
        if (interface)
          for (std::size_t t = 0; t < nk && !cross_any; ++t) cross_any = gm_[kp[t]] != mati;
        // Instantiated with and without conductivity: its sqrt (errno again) keeps that
        // variant scalar, the common one vectorises; and with the interface factors only for
        // a particle that has a neighbour of another material.
        auto pair_loop = [&](auto conduct_tag, auto interface_tag) {
          constexpr bool Conduct = decltype(conduct_tag)::value;
          constexpr bool Interface = decltype(interface_tag)::value;
          SPH_FORCE_SIMD(omp simd reduction(+ : ax, ay, az, dudt) reduction(max : vmax))
          for (std::size_t t = 0; t < nk; ++t) {
            const std::uint32_t k = kp[t];
            double dx = xi - gx[k], dy = yi - gy[k], dz = zi - gz[k];
            dx = tree::wrap_separation(dx, px, Lx);
            dy = tree::wrap_separation(dy, py, Ly);
            dz = tree::wrap_separation(dz, pz, Lz);
            const double r2 = tr2[k];
            const double r = rr[t];
            const double r_inv = 1.0 / r;
            // grad_i W(h) = dW/dr(r, h) r_ij / r; f' is zero outside each particle's support.
            const double dWi = dWn_i * K::df(r * Hinv_i) * r_inv;
            const double dWj = gdW[k] * K::df(r * gHi[k]) * r_inv;
            const double vx = vxi - gvx[k], vy = vyi - gvy[k], vz = vzi - gvz[k];
            const double vr = vx * dx + vy * dy + vz * dz;
            double f, e;
            if constexpr (Interface) {
              // P_i/(Omega_i rho_i^2) rho_i/rho_j and P_j/(Omega_j rho_j^2) rho_j/rho_i across
              // materials (interface.hpp), 1 and 1 within one.
              const bool cross = gm_[k] != mati;
              const double fi = cross ? rhoi * gri[k] : 1.0;
              const double fj = cross ? grho[k] * rhoi_inv : 1.0;
              f = pti * fi * dWi + gpt[k] * fj * dWj;
              e = pti * fi * dWi * vr;
            } else {
              f = pti * dWi + gpt[k] * dWj;
              e = pti * dWi * vr;
            }
            const double sig = signal_velocity(ci, gc[k], vr * r_inv);
            vmax = std::max(vmax, sig);
            if (viscous || Conduct) {
              const double dW_mean = 0.5 * (dWi + dWj);
              const double rho_ij = 0.5 * (rhoi + grho[k]);
              if (viscous) {
                const double pi_ij =
                    monaghan_viscosity(vr, r2, 0.5 * (hi + gh[k]), 0.5 * (ci + gc[k]), rho_ij,
                                       alpha, beta, 0.5 * (bali + gbal[k]));
                f += pi_ij * dW_mean;
                e += 0.5 * pi_ij * dW_mean * vr;
              }
              if (Conduct) {
                // Price 2008, eq. 28: du_i/dt += sum_j m_j alpha_u v_sig^u (u_i - u_j)/rho_ij
                // r_hat . grad_i W_ij, and r_hat . grad W = dW/dr = dW_mean * r here.
                e += alpha_u * conductivity_signal(Pi, gP[k], rho_ij) * (ui - gu[k]) / rho_ij *
                     dW_mean * r;
              }
            }
            const double mj = gm[k];
            ax -= mj * f * dx;
            ay -= mj * f * dy;
            az -= mj * f * dz;
            dudt += mj * e;
          }
        };
        if (conduct) {
          if (cross_any)
            pair_loop(std::true_type{}, std::true_type{});
          else
            pair_loop(std::true_type{}, std::false_type{});
        } else {
          if (cross_any)
            pair_loop(std::false_type{}, std::true_type{});
          else
            pair_loop(std::false_type{}, std::false_type{});
        }
        a.x[i] = ax;
        a.y[i] = ay;
        a.z[i] = az;
        du[i] = dudt;
        vsig[i] = std::max(vmax, 2.0 * c[i]);
      }
      pairs += local_pairs;
    }
  }
  return {pairs};
}

}  // namespace

ForceStats compute_hydro_forces(Particles& p, tree::NeighbourSearch& search,
                                const ForceConfig& config) {
  for (Field f : {Field::acceleration, Field::internal_energy_rate, Field::signal_velocity})
    p.require(f);
  return kernels::with_kernel(config.hydro->kernel, config.dimension, [&](auto kernel) {
    return run<decltype(kernel)>(p, search, config);
  });
}

}  // namespace sph::physics
