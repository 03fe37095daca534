#pragma once
// A layer's temperature profile, as `--thermal` and the third field of `--layer` spell it:
//   isothermal   T = T_top throughout the layer
//   power=A      T = K rho^A with K fixed at the layer's top (WoMa's "power=A"; A = 0 is
//                isothermal; WoMa: Ruiz-Bonilla et al. 2021, MNRAS 500, 2861)
//   adiabatic    isentropic from the layer's top (dT/dP along an isentrope, profile_eos.hpp)
#include <string>
#include <string_view>

namespace sph::icgen {

enum class ThermalKind { isothermal, power_law, adiabatic };

struct Thermal {
  ThermalKind kind = ThermalKind::isothermal;
  double exponent = 0.0;  ///< A of power=A
};

/// Parse a thermal spec. Throws InputError(where, ...) naming the text if it is not one of the
/// forms above (or A is not a finite number).
Thermal parse_thermal(std::string_view text, const std::string& where);
/// The spec back as text ("isothermal", "power=0.5", "adiabatic").
std::string to_string(const Thermal& thermal);

}  // namespace sph::icgen
