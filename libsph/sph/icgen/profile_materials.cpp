#include "sph/icgen/profile_materials.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "sph/core/error.hpp"
#include "sph/eos/material_ids.hpp"
#include "sph/eos/materials.hpp"

namespace sph::icgen {
namespace {

/// rho(P, T) for a profile. The inward integration asks for densities along a continuous
/// path, so Newton's method in x = ln rho on P(e^x, u(e^x, T)) / P - 1 from the previous
/// answer converges in a few steps; eos::material_density (a scan from the densest state,
/// then Brent: the condensed branch) starts the path and takes over whenever Newton fails
/// (non-increasing P(rho), no convergence in 30 steps, or a step leaving the floored region).
struct ContinuedDensity {
  std::shared_ptr<const eos::Material> m;
  std::shared_ptr<double> hint = std::make_shared<double>(0.0);

  double pressure_at(double x, double T) const {
    const double rho = std::exp(x);
    return eos::material_pressure(*m, rho, eos::material_internal_energy(*m, rho, T));
  }

  double operator()(double P, double T) const {
    if (*hint > 0 && P > 0) {
      double x = std::log(*hint);
      constexpr double dx = 1e-7;
      for (int it = 0; it < 30; ++it) {
        const double g = pressure_at(x, T) / P - 1.0;
        const double slope = (pressure_at(x + dx, T) - pressure_at(x - dx, T)) / (2 * dx * P);
        if (!(slope > 0) || !std::isfinite(g)) break;
        const double step = std::clamp(-g / slope, -0.1, 0.1);
        x += step;
        if (std::abs(step) < 1e-13 || std::abs(g) < 1e-14) {
          *hint = std::exp(x);
          return *hint;
        }
      }
    }
    *hint = eos::material_density(*m, P, T);
    return *hint;
  }
};

}  // namespace

LayerEos layer_eos_from_material(const eos::Material& material) {
  auto m = std::make_shared<const eos::Material>(material);
  LayerEos eos;
  eos.material_id = static_cast<int>(m->id);
  eos.name = m->name.empty() ? eos::material_name(m->id) : m->name;
  eos.density = ContinuedDensity{m};
  eos.reference_density = m->rho_ref;
  eos.pressure = [m](double rho, double T) {
    return eos::material_pressure(*m, rho, eos::material_internal_energy(*m, rho, T));
  };
  eos.internal_energy = [m](double rho, double T) {
    return eos::material_internal_energy(*m, rho, T);
  };
  switch (m->kind) {
    case eos::EosKind::tillotson:
      eos.adiabatic_dT_dP = adiabat_from_cold_curve(
          [m](double rho, double u) { return eos::material_pressure(*m, rho, u); },
          [m](double rho) { return (*m->cold)(rho); }, m->tillotson.c_v, eos.density);
      break;
    case eos::EosKind::ideal_gas: {
      const double gamma = m->ideal.gamma;
      eos.adiabatic_dT_dP = [gamma](double P, double T) { return (gamma - 1.0) / gamma * T / P; };
      break;
    }
    case eos::EosKind::table:
      // First law with the table's u(rho, T) and P(rho, u): the same isentrope the EOS
      // integrates for tables without entropy, without an ODE per call.
      eos.adiabatic_dT_dP = adiabat_from_first_law(
          [m](double rho, double u) { return eos::material_pressure(*m, rho, u); },
          [m](double rho, double T) { return eos::material_internal_energy(*m, rho, T); },
          eos.density);
      break;
  }
  return eos;
}

LayerEos builtin_layer_eos(int material_id, const std::string& where) {
  static const eos::Materials builtins = eos::Materials::with_builtins();
  if (!builtins.has(material_id))
    throw InputError(where, "material " + eos::material_name(material_id) + " (ID " +
                                std::to_string(material_id) +
                                ") has no built-in equation of state (tables need their file)");
  return layer_eos_from_material(builtins.material(material_id));
}

}  // namespace sph::icgen
