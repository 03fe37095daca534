#include "sph/icgen/profile_eos.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sph::icgen {

LayerEos incompressible_eos(double rho, double c_v, int material_id, std::string name) {
  LayerEos eos;
  eos.material_id = material_id;
  eos.name = std::move(name);
  eos.density = [rho](double, double) { return rho; };
  eos.internal_energy = [c_v](double, double T) { return c_v * T; };
  eos.adiabatic_dT_dP = [](double, double) { return 0.0; };
  return eos;
}

LayerEos polytrope_eos(double K, double n, int material_id, std::string name) {
  LayerEos eos;
  eos.material_id = material_id;
  eos.name = std::move(name);
  // rho = (P/K)^(n/(n+1)): the inverse of P = K rho^(1+1/n).
  eos.density = [K, n](double P, double) { return std::pow(P / K, n / (n + 1.0)); };
  eos.internal_energy = [K, n](double rho, double) {
    return n * K * std::pow(rho, 1.0 + 1.0 / n) / rho;
  };
  // Barotropic: temperature plays no part; keep it constant along the adiabat.
  eos.adiabatic_dT_dP = [](double, double) { return 0.0; };
  eos.pressure = [K, n](double rho, double) { return K * std::pow(rho, 1.0 + 1.0 / n); };
  return eos;
}

std::function<double(double P, double T)> adiabat_from_cold_curve(
    std::function<double(double rho, double u)> pressure, std::function<double(double rho)> u_cold,
    double c_v, std::function<double(double P, double T)> density) {
  return [pressure = std::move(pressure), u_cold = std::move(u_cold), c_v,
          density = std::move(density)](double P, double T) {
    const double rho = density(P, T);
    const double u = u_cold(rho) + c_v * T;
    const double drho = 1e-6 * rho;
    // u_cold is the T = 0 isentrope: du_cold/drho = P(rho, u_cold)/rho^2 exactly.
    const double du_cold = pressure(rho, u_cold(rho)) / (rho * rho);
    const double p = pressure(rho, u);
    const double dP_drho_u = (pressure(rho + drho, u) - pressure(rho - drho, u)) / (2.0 * drho);
    const double du = 1e-6 * std::max(std::abs(u), 1.0);
    const double dP_du_rho = (pressure(rho, u + du) - pressure(rho, u - du)) / (2.0 * du);
    const double dT_drho = (p / (rho * rho) - du_cold) / c_v;
    const double dP_drho_s = dP_drho_u + p / (rho * rho) * dP_du_rho;
    return dT_drho / dP_drho_s;
  };
}

std::function<double(double P, double T)> adiabat_from_first_law(
    std::function<double(double rho, double u)> pressure,
    std::function<double(double rho, double T)> internal_energy,
    std::function<double(double P, double T)> density) {
  return [pressure = std::move(pressure), internal_energy = std::move(internal_energy),
          density = std::move(density)](double P, double T) {
    const double rho = density(P, T);
    const double u = internal_energy(rho, T);
    const double drho = 1e-6 * rho, dT = 1e-6 * T;
    const double u_rho =
        (internal_energy(rho + drho, T) - internal_energy(rho - drho, T)) / (2 * drho);
    const double u_T = (internal_energy(rho, T + dT) - internal_energy(rho, T - dT)) / (2 * dT);
    const double p = pressure(rho, u);
    const double dP_drho_u = (pressure(rho + drho, u) - pressure(rho - drho, u)) / (2 * drho);
    const double du = 1e-6 * std::max(std::abs(u), 1.0);
    const double dP_du_rho = (pressure(rho, u + du) - pressure(rho, u - du)) / (2 * du);
    const double dT_drho = (p / (rho * rho) - u_rho) / u_T;
    return dT_drho / (dP_drho_u + p / (rho * rho) * dP_du_rho);
  };
}

}  // namespace sph::icgen
