#pragma once
// Independent re-implementations for the hydro twins (issue 19, issue 27): the pieces a
// brute-force check needs, written here from the published formulas and not taken from the
// library, so that a bug in the library's version cannot hide in the check.
//  - minimum image: the shortest of the three images d - L, d, d + L (a different
//    construction from tree::wrap_separation's two-sided select);
//  - the Wendland (1995) C2 kernel in 3D in the Dehnen & Aly (2012, MNRAS 425, 1068) form with
//    SWIFT's smoothing-length convention: W(r, h) = 21/(2 pi H^3) (1 - q)^4 (1 + 4 q),
//    q = r/H, H = gamma h, gamma = sqrt(15)/2 (Dehnen & Aly 2012, table 1: H/h for the C2
//    kernel in 3D), and its r- and h-derivatives by differentiating that expression.
#include <array>
#include <cmath>
#include <cstddef>
#include <random>

#include "sph/core/particles.hpp"

namespace sph::test {

/// Minimum image of the separation d along an axis of length L (periodic) or d (open):
/// whichever of d - L, d, d + L is shortest. Valid for |d| < L (both points in the box).
inline double own_min_image(double d, bool periodic, double L) {
  if (!periodic) return d;
  double best = d;
  for (const double cand : {d - L, d + L})
    if (std::abs(cand) < std::abs(best)) best = cand;
  return best;
}

/// Wendland C2, 3D, written out (not the library's kernel tags).
struct OwnWendlandC2 {
  static constexpr double pi = 3.14159265358979323846;
  static double gamma() { return std::sqrt(15.0) / 2.0; }
  static double norm() { return 21.0 / (2.0 * pi); }
  /// W(r, h).
  static double W(double r, double h) {
    const double H = gamma() * h, q = r / H;
    if (q >= 1) return 0.0;
    const double t = 1 - q;
    return norm() / (H * H * H) * t * t * t * t * (1 + 4 * q);
  }
  /// dW/dr(r, h): d/dq [(1 - q)^4 (1 + 4 q)] = -20 q (1 - q)^3, times 1/H.
  static double dWdr(double r, double h) {
    const double H = gamma() * h, q = r / H;
    if (q >= 1) return 0.0;
    const double t = 1 - q;
    return norm() / (H * H * H * H) * (-20.0 * q * t * t * t);
  }
  /// dW/dh at fixed r: W = C H^-3 w(r/H) with H = gamma h gives
  /// dW/dh = -(3 W + r dW/dr) / h.
  static double dWdh(double r, double h) { return -(3.0 * W(r, h) + r * dWdr(r, h)) / h; }
};

// ---- pair terms from the papers -----------------------------------------------------------

/// Balsara (1995, J. Comput. Phys. 121, 357): f = |div v| / (|div v| + |curl v| + 1e-4 c/h),
/// the 1e-4 c/h term keeping the denominator finite in a flow at rest.
inline double balsara_formula(double div_v, double curl_v, double c, double h) {
  return std::abs(div_v) / (std::abs(div_v) + std::abs(curl_v) + 0.0001 * c / h);
}

/// Monaghan (1992, ARA&A 30, 543, eqs. 4.1-4.2): for v_ij . r_ij < 0
///   mu_ij = h_ij v_ij . r_ij / (r_ij^2 + eta^2), eta^2 = 0.01 h_ij^2,
///   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij, and 0 for receding pairs;
/// times the pair's Balsara factor f_ij.
inline double monaghan_formula(double vr, double r2, double h_ij, double c_ij, double rho_ij,
                               double alpha, double beta, double f_ij) {
  if (!(vr < 0)) return 0.0;
  const double eta2 = 0.01 * h_ij * h_ij;
  const double mu = h_ij * vr / (r2 + eta2);
  return f_ij * (beta * mu * mu - alpha * c_ij * mu) / rho_ij;
}

/// Monaghan (1997, J. Comput. Phys. 136, 298): v_sig = c_i + c_j - beta w_ij with
/// w_ij = v_ij . r_hat_ij for approaching pairs (w < 0) and 0 otherwise; beta = 3 (SWIFT's and
/// the library's stated choice).
inline double signal_formula(double c_i, double c_j, double w) {
  return c_i + c_j + (w < 0 ? -3.0 * w : 0.0);
}

/// Price (2008, J. Comput. Phys. 227, 10040, sec. 4): v_sig^u = sqrt(|P_i - P_j| / rho_ij),
/// zero across a contact discontinuity in pressure balance.
inline double conductivity_formula(double P_i, double P_j, double rho_ij) {
  return std::sqrt(std::abs(P_i - P_j) / rho_ij);
}

/// The fields the density and force loops read or write, allocated.
inline void require_hydro_fields(Particles& p) {
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::density, Field::pressure, Field::sound_speed,
                  Field::grad_h, Field::velocity_divergence, Field::velocity_curl,
                  Field::neighbour_count, Field::acceleration, Field::internal_energy_rate,
                  Field::signal_velocity, Field::particle_id})
    p.require(f);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
}

/// Ideal gas (gamma 5/3) pressure and sound speed from the density and u on `p`.
inline void set_ideal_gas(Particles& p) {
  const Particles& cp = p;
  const auto rho = cp.real(Field::density);
  const auto u = cp.real(Field::internal_energy);
  auto P = p.real(Field::pressure);
  auto c = p.real(Field::sound_speed);
  for (std::size_t i = 0; i < p.size(); ++i) {
    P[i] = 2.0 / 3.0 * rho[i] * u[i];
    c[i] = std::sqrt(5.0 / 3.0 * P[i] / rho[i]);
  }
}

}  // namespace sph::test
