#include "sph/physics/hydro/forces.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/kernels/kernel_eval.hpp"
#include "sph/physics/hydro/pair_terms.hpp"

namespace sph::physics {
namespace {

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

  search.update_support(h, K::gamma);
  std::size_t pairs = 0;
  search.for_each_group(tree::NeighbourMode::symmetric, [&](std::uint32_t first,
                                                            std::uint32_t last,
                                                            std::span<const std::uint32_t> cand) {
    std::size_t local_pairs = 0;
    for (std::uint32_t i = first; i < last; ++i) {
      const double Hi = K::gamma * h[i];
      double ax = 0, ay = 0, az = 0, dudt = 0, vmax = 0;
      for (std::uint32_t j : cand) {
        if (j == i) continue;
        const double dx = boundary.min_image(x.x[i] - x.x[j], 0);
        const double dy = boundary.min_image(x.y[i] - x.y[j], 1);
        const double dz = boundary.min_image(x.z[i] - x.z[j], 2);
        const double r2 = dx * dx + dy * dy + dz * dz;
        const double Hj = K::gamma * h[j];
        const double Hmax = std::max(Hi, Hj);
        if (r2 >= Hmax * Hmax || r2 == 0) continue;
        ++local_pairs;
        const double r = std::sqrt(r2);
        const double r_inv = 1.0 / r;
        const double dWi = kernels::kernel_dWdr<K>(r, h[i]) * r_inv;  // grad_i W(h_i) = dWi r_ij
        const double dWj = kernels::kernel_dWdr<K>(r, h[j]) * r_inv;
        const double vx = v.x[i] - v.x[j], vy = v.y[i] - v.y[j], vz = v.z[i] - v.z[j];
        const double vr = vx * dx + vy * dy + vz * dz;
        double f = p_term[i] * dWi + p_term[j] * dWj;
        double e = p_term[i] * dWi * vr;
        const double sig = signal_velocity(c[i], c[j], vr * r_inv);
        vmax = std::max(vmax, sig);
        if (viscous || conduct) {
          const double dW_mean = 0.5 * (dWi + dWj);
          const double rho_ij = 0.5 * (rho[i] + rho[j]);
          if (viscous) {
            const double pi_ij = monaghan_viscosity(vr, r2, 0.5 * (h[i] + h[j]),
                                                    0.5 * (c[i] + c[j]), rho_ij, alpha, beta,
                                                    0.5 * (balsara[i] + balsara[j]));
            f += pi_ij * dW_mean;
            e += 0.5 * pi_ij * dW_mean * vr;
          }
          if (conduct) {
            // Price 2008, eq. 28: du_i/dt += sum_j m_j alpha_u v_sig^u (u_i - u_j)/rho_ij
            // r_hat . grad_i W_ij, and r_hat . grad W = dW/dr = dW_mean * r here.
            e += alpha_u * conductivity_signal(P[i], P[j], rho_ij) * (u[i] - u[j]) / rho_ij *
                 dW_mean * r;
          }
        }
        ax -= m[j] * f * dx;
        ay -= m[j] * f * dy;
        az -= m[j] * f * dz;
        dudt += m[j] * e;
      }
      a.x[i] = ax;
      a.y[i] = ay;
      a.z[i] = az;
      du[i] = dudt;
      vsig[i] = std::max(vmax, 2.0 * c[i]);
    }
#pragma omp atomic
    pairs += local_pairs;
  });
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
