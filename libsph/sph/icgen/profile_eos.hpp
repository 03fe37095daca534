#pragma once
// The equation of state as the hydrostatic-profile solver sees one layer's material: the few
// functions of (P, T) it needs, kept apart from sph/eos so that the solver is tested against
// analytic materials (incompressible, polytrope) and takes the real ones through an adaptor
// (profile_materials.hpp).
#include <functional>
#include <limits>
#include <string>

namespace sph::icgen {

/// One material for `solve_profile`. SI throughout.
struct LayerEos {
  int material_id = -1;  ///< SWIFT material ID written to the profile (any number for tests)
  std::string name;      ///< for messages
  /// Density (kg/m^3) at pressure P (Pa) and temperature T (K). Required.
  std::function<double(double P, double T)> density;
  /// Specific internal energy (J/kg) at density rho and temperature T. Required.
  std::function<double(double rho, double T)> internal_energy;
  /// Pressure (Pa) at density rho and temperature T. Optional: power-law layers solve
  /// P(rho, K rho^A) = P with it; a barotropic test EOS may leave it empty.
  std::function<double(double rho, double T)> pressure;
  /// (dT/dP) along an isentrope (K/Pa) at (P, T). Only adiabatic layers call it; empty means
  /// the material offers no adiabats (the solver then refuses `adiabatic` for it).
  std::function<double(double P, double T)> adiabatic_dT_dP;
  /// The material's reference (solid) density, kg/m^3, if it has one (Tillotson rho0; NaN for
  /// an ideal gas or unknown): used only to warn about layers far below it (profile_check.hpp).
  double reference_density = std::numeric_limits<double>::quiet_NaN();
};

/// Uniform density `rho`, whatever P and T: the incompressible sphere of the textbooks
/// (P_c = 2 pi G rho^2 R^2 / 3). u = c_v T, c_v given. Adiabats are isothermal (dT/dP = 0:
/// no P dV work on an incompressible medium).
LayerEos incompressible_eos(double rho, double c_v = 1.0e3, int material_id = 900,
                            std::string name = "incompressible");

/// Polytrope P = K rho^(1 + 1/n) (Chandrasekhar 1939, ch. IV), independent of T: the
/// Lane-Emden test material. u = n P / rho (the ideal-gas energy for gamma = 1 + 1/n).
LayerEos polytrope_eos(double K, double n, int material_id = 901, std::string name = "polytrope");

/// The adiabat of a material written u = u_cold(rho) + c_v T (Tillotson as used by WoMa and
/// SWIFT): along an isentrope du = P/rho^2 drho (first law, ds = 0), so
///   c_v dT/drho = P(rho, u)/rho^2 - du_cold/drho,
/// and dT/dP = (dT/drho) / (dP/drho)_s with (dP/drho)_s = dP/drho|_u + (P/rho^2) dP/du|_rho
/// (the square of the sound speed). `pressure(rho, u)` and `u_cold(rho)` come from the EOS;
/// du_cold/drho = P(rho, u_cold)/rho^2 (the cold curve is the T = 0 isentrope), so c_v dT/drho
/// is the thermal pressure over rho^2; the partials of P are central differences (relative
/// step 1e-6, error ~1e-12 relative, below the ODE tolerance). `density(P, T)` must be the
/// layer's density.
std::function<double(double P, double T)> adiabat_from_cold_curve(
    std::function<double(double rho, double u)> pressure, std::function<double(double rho)> u_cold,
    double c_v, std::function<double(double P, double T)> density);

/// The adiabat of any material given as P(rho, u) and u(rho, T) (tables): the first law at
/// ds = 0, du = P/rho^2 drho, with du = u_rho drho + u_T dT, gives
///   dT/drho|_s = (P/rho^2 - u_rho) / u_T,   dT/dP|_s = dT/drho|_s / (dP/drho)_s,
/// (dP/drho)_s = dP/drho|_u + (P/rho^2) dP/du|_rho; all partials by central differences
/// (relative steps 1e-6; on a bilinear table they are the cells' own slopes).
std::function<double(double P, double T)> adiabat_from_first_law(
    std::function<double(double rho, double u)> pressure,
    std::function<double(double rho, double T)> internal_energy,
    std::function<double(double P, double T)> density);

}  // namespace sph::icgen
