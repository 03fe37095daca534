#pragma once
// Pure pair terms of the hydro force loop, kept apart from the loop that drives them
// (SPH-EXA's *_kern.hpp style), so each can be tested alone.
#include <algorithm>
#include <cmath>

namespace sph::physics {

/// Balsara (1995) switch f = |div v| / (|div v| + |curl v| + 1e-4 c/h): ~1 in shocks, ~0 in
/// shear flows, where artificial viscosity would only do harm.
inline double balsara_factor(double div_v, double curl_v, double c, double h) {
  const double a = std::abs(div_v);
  const double denom = a + curl_v + 1e-4 * c / h;
  return denom > 0 ? a / denom : 1.0;
}

/// Monaghan (1992) artificial viscosity Pi_ij (Monaghan 1992, ARA&A 30, 543, eq. 4.1-4.3),
/// for approaching pairs only (v_ij . r_ij < 0, else 0):
///   mu_ij = h_ij v_ij.r_ij / (r_ij^2 + 0.01 h_ij^2),
///   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,
/// with pair means h_ij, c_ij, rho_ij, scaled by the pair's mean Balsara factor.
inline double monaghan_viscosity(double vr, double r2, double h_ij, double c_ij, double rho_ij,
                                 double alpha, double beta, double balsara_ij) {
  if (vr >= 0) return 0.0;
  const double mu = h_ij * vr / (r2 + 0.01 * h_ij * h_ij);
  return balsara_ij * (-alpha * c_ij * mu + beta * mu * mu) / rho_ij;
}

/// Pairwise signal velocity for the time step (Monaghan 1997, J. Comput. Phys. 136, 298,
/// eq. 4.4 with beta = 3/2 alpha... taken as 3): v_sig = c_i + c_j - 3 min(0, v_ij . r_hat).
inline double signal_velocity(double c_i, double c_j, double vr_over_r) {
  return c_i + c_j - 3.0 * std::min(0.0, vr_over_r);
}

/// Price (2008) artificial conductivity signal speed v_sig^u = sqrt(|P_i - P_j| / rho_ij)
/// (Price 2008, J. Comput. Phys. 227, 10040, eq. 29): it acts only where pressure is not in
/// balance, so contact discontinuities in pressure equilibrium are not smeared.
inline double conductivity_signal(double P_i, double P_j, double rho_ij) {
  return std::sqrt(std::abs(P_i - P_j) / rho_ij);
}

}  // namespace sph::physics
