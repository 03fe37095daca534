#include "sph/icgen/profile_thermal.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sph/core/error.hpp"

namespace sph::icgen {

Thermal parse_thermal(std::string_view text, const std::string& where) {
  if (text == "isothermal") return {ThermalKind::isothermal, 0.0};
  if (text == "adiabatic") return {ThermalKind::adiabatic, 0.0};
  constexpr std::string_view power = "power=";
  if (text.substr(0, power.size()) == power) {
    const std::string number(text.substr(power.size()));
    char* end = nullptr;
    const double a = std::strtod(number.c_str(), &end);
    if (!number.empty() && end == number.c_str() + number.size() && std::isfinite(a))
      return {ThermalKind::power_law, a};
  }
  throw InputError(where, "thermal profile '" + std::string(text) +
                              "' is not isothermal, power=A (A a number) or adiabatic");
}

std::string to_string(const Thermal& thermal) {
  switch (thermal.kind) {
    case ThermalKind::isothermal: return "isothermal";
    case ThermalKind::adiabatic: return "adiabatic";
    case ThermalKind::power_law: {
      char buf[64];
      std::snprintf(buf, sizeof buf, "power=%.17g", thermal.exponent);
      return buf;
    }
  }
  return "isothermal";
}

}  // namespace sph::icgen
