#pragma once
// Ideal gas, P = (gamma - 1) rho u (e.g. Monaghan 1992 sec. 2; SWIFT's planetary ID 0 uses
// gamma = 5/3). Temperature from u = c_v T with c_v = k_B / ((gamma - 1) mu m_u), so a mean
// molecular weight mu (in atomic mass units) fixes the temperature scale; it does not enter
// P or c. Entropy: s = c_v ln T - (k_B / (mu m_u)) ln rho, zero at T = 1 K, rho = 1 kg/m^3
// (the Sackur-Tetrode form up to its constant; only differences are meaningful).
#include <cmath>

#include "sph/core/constants.hpp"

namespace sph::eos {

struct IdealGasParams {
  double gamma = 5.0 / 3.0;  ///< adiabatic index (SWIFT's ID 0 default)
  double mu = 1.0;           ///< mean molecular weight in atomic mass units (stated default)

  /// Specific heat at constant volume, J/kg/K.
  double c_v() const { return constants::k_B / ((gamma - 1.0) * mu * constants::atomic_mass); }
};

inline double ideal_gas_pressure(const IdealGasParams& p, double rho, double u) {
  return (p.gamma - 1.0) * rho * u;
}

/// Adiabatic sound speed c^2 = gamma P / rho = gamma (gamma - 1) u.
inline double ideal_gas_sound_speed(const IdealGasParams& p, double u) {
  return std::sqrt(std::fmax(p.gamma * (p.gamma - 1.0) * u, 0.0));
}

inline double ideal_gas_entropy(const IdealGasParams& p, double rho, double u) {
  const double cv = p.c_v();
  return cv * std::log(u / cv) - (p.gamma - 1.0) * cv * std::log(rho);
}

}  // namespace sph::eos
