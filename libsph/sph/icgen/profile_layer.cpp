#include "sph/icgen/profile_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/core/root.hpp"

namespace sph::icgen {
namespace {

/// Density of a power-law layer at pressure P: the root of P(rho, K rho^a) = P, one equation
/// in rho alone (WoMa solves the same one by bisection). The root taken is the one that
/// continues the profile: from `hint`, the density of the last accepted step, a bracket grows
/// geometrically towards the sign change, then Brent in ln rho. (The nested form
/// rho = density(P, K rho^a), iterated, ran away as soon as a trial temperature had no
/// condensed root: power = 2 from a granite surface.) A barotropic test EOS without `pressure`
/// does not depend on T: density(P, T(hint)) is its answer. T = T_top (rho/rho_top)^a is
/// K rho^a with K = T_top / rho_top^a.
double power_law_density(const LayerEos& eos, double P, double T_top, double rho_top, double a,
                         double hint, const std::string& name) {
  auto T_at = [&](double rho) { return T_top * std::pow(rho / rho_top, a); };
  if (!eos.pressure) return eos.density(P, T_at(hint));
  auto g = [&](double x) {
    const double rho = std::exp(x);
    return eos.pressure(rho, T_at(rho)) - P;
  };
  double x0 = std::log(hint), g0 = g(x0);
  if (g0 == 0) return hint;
  // Denser when the pressure is short, lighter when it is over.
  const double direction = g0 < 0 ? 1.0 : -1.0;
  double step = 1e-3;
  for (int it = 0; it < 60; ++it, step *= 2) {
    const double x1 = x0 + direction * step;
    const double g1 = g(x1);
    if (!std::isfinite(g1)) break;
    if ((g1 < 0) != (g0 < 0) || g1 == 0) {
      if (g1 == 0) return std::exp(x1);
      return std::exp(brent_root(g, std::min(x0, x1), std::max(x0, x1),
                                 "profile: power-law density of layer '" + name + "'", 1e-14));
    }
    x0 = x1;
    g0 = g1;
  }
  throw NumericalError("profile: power-law temperature T = K rho^" + format_number(a) +
                       " of layer '" + name + "' gives no density at P = " + format_number(P) +
                       " Pa (searched from " + format_number(hint) + " to " +
                       format_number(std::exp(x0)) + " kg/m^3)");
}

}  // namespace

LayerRelation LayerRelation::anchored(const ProfileLayer& layer, double P_top, double T_top) {
  LayerRelation rel;
  rel.layer = &layer;
  rel.T_top = T_top;
  if (layer.thermal.kind == ThermalKind::power_law) {
    // K fixed at the layer's top: T_top = K rho_top^a (WoMa's power=a).
    rel.rho_top = layer.eos.density(P_top, T_top);
    rel.K = T_top / std::pow(rel.rho_top, layer.thermal.exponent);
    rel.P_top = P_top;
    rel.rho_hint = rel.rho_top;
  }
  return rel;
}

void LayerRelation::accept(double P, double T_state) const {
  if (layer->thermal.kind != ThermalKind::power_law) return;
  double rho = 0, T = 0;
  local(P, T_state, rho, T);
  rho_hint = rho;
}

void LayerRelation::local(double P, double T_state, double& rho, double& T) const {
  const LayerEos& eos = layer->eos;
  switch (layer->thermal.kind) {
    case ThermalKind::isothermal:
      T = T_top;
      rho = eos.density(P, T);
      break;
    case ThermalKind::adiabatic:
      T = T_state;
      rho = eos.density(P, T);
      break;
    case ThermalKind::power_law: {
      const double a = layer->thermal.exponent;
      // The anchor is the top's state by definition, so that T_top comes back exactly.
      rho = P == P_top ? rho_top : power_law_density(eos, P, T_top, rho_top, a, rho_hint, eos.name);
      T = T_top * std::pow(rho / rho_top, a);
      break;
    }
  }
  if (!(rho > 0) || !std::isfinite(rho))
    throw NumericalError("profile: layer '" + eos.name + "' gives density " + format_number(rho) +
                         " at P = " + format_number(P) + " Pa, T = " + format_number(T) + " K");
}

}  // namespace sph::icgen
