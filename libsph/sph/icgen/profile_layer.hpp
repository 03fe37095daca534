#pragma once
// The density-temperature relation of one layer of a hydrostatic body, anchored at the layer's
// top: what the spherical solver (profile.cpp) and the spinning one (spin_profile.cpp) ask of
// a layer at each pressure.
#include "sph/icgen/profile.hpp"

namespace sph::icgen {

struct LayerRelation {
  const ProfileLayer* layer = nullptr;
  double T_top = 0, K = 0;        ///< K of T = K rho^A (power-law layers)
  double P_top = 0, rho_top = 0;  ///< a power-law layer's anchor
  /// The density of the last accepted step of a power-law layer: where its root search starts
  /// (rejected trial stages must not move it).
  mutable double rho_hint = 0;

  /// The layer anchored at (P_top, T_top): isothermal at T_top, an adiabat or a power law
  /// through that state (WoMa's power=A fixes K there).
  static LayerRelation anchored(const ProfileLayer& layer, double P_top, double T_top);

  /// Density and temperature at pressure P; T_state is the temperature an adiabatic layer's
  /// integration carries (ignored otherwise).
  void local(double P, double T_state, double& rho, double& T) const;

  /// Marks the state (P, T_state) as accepted by the integration (moves the root's start).
  void accept(double P, double T_state) const;
};

}  // namespace sph::icgen
