#include "sph/icgen/profile_options.hpp"

#include <cmath>
#include <cstdio>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/icgen/profile_args.hpp"
#include "sph/icgen/profile_materials.hpp"

namespace sph::icgen {
namespace {

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

double positive(double x, const char* option) {
  if (!(x > 0) || !std::isfinite(x))
    throw InputError(option, "must be a positive number, got " + fmt(x));
  return x;
}

}  // namespace

void add_profile_options(CLI::App& cmd, ProfileOptions& o) {
  auto* mass = cmd.add_option("--mass", o.mass, "total mass (then the radius is found)");
  cmd.add_option("--mass-unit", o.mass_unit, "unit of --mass")
      ->check(CLI::IsMember({"earth", "kg"}));
  auto* radius =
      cmd.add_option("--radius", o.radius, "radius (instead of --mass: then the mass is found)");
  cmd.add_option("--radius-unit", o.radius_unit, "unit of --radius")
      ->check(CLI::IsMember({"km", "m", "earth"}));
  mass->excludes(radius);
  cmd.add_option("--layer", o.layers,
                 "MATERIAL[:MASS_FRACTION[:THERMAL]], innermost first, repeated; MATERIAL is a "
                 "name (iron, granite, basalt, water, ice, ideal_gas, ...) or a SWIFT ID; the "
                 "last layer's fraction may be left out (the rest)")
      ->required()
      ->take_all();
  cmd.add_option("--surface-pressure", o.surface_pressure,
                 "Pa, > 0 (1 bar: a rocky surface's atmosphere, ~1e-6 of the central pressure "
                 "of a Mars-size body)");
  cmd.add_option("--surface-temperature", o.surface_temperature, "K, > 0");
  cmd.add_option("--thermal", o.thermal,
                 "temperature profile of layers without their own: isothermal | power=A "
                 "(T = K rho^A, K fixed at the layer's top, as WoMa) | adiabatic");
  cmd.add_option("--profile-rows", o.rows, "about this many rows in the profile (>= 16)");
  cmd.add_option("--tolerance", o.tolerance,
                 "relative accuracy of the root: mass left at the centre |m(0)|/M");
}

ProfileSpec ProfileOptions::spec() const {
  ProfileSpec s;
  if (!mass && !radius) throw UsageError("give --mass or --radius");
  if (mass) {
    s.mass = positive(*mass, "--mass") *
             (mass_unit == "earth" ? constants::earth_mass : 1.0);
  } else {
    const double unit =
        radius_unit == "km" ? 1e3 : radius_unit == "earth" ? constants::earth_radius : 1.0;
    s.radius = positive(*radius, "--radius") * unit;
  }
  s.surface_pressure = positive(surface_pressure, "--surface-pressure");
  s.surface_temperature = positive(surface_temperature, "--surface-temperature");
  if (!(tolerance >= 1e-12 && tolerance <= 1e-2))
    throw InputError("--tolerance", "must be in [1e-12, 1e-2], got " + fmt(tolerance));
  if (rows < 16 || rows > 10000000)
    throw InputError("--profile-rows", "must be in [16, 1e7], got " + std::to_string(rows));
  s.tolerance = tolerance;
  s.rows = rows;
  const Thermal default_thermal = parse_thermal(thermal, "--thermal");
  std::vector<LayerArg> args;
  for (const auto& text : layers) args.push_back(parse_layer_arg(text, "--layer"));
  const std::vector<double> fractions = resolve_mass_fractions(args, "--layer");
  for (std::size_t k = 0; k < args.size(); ++k) {
    ProfileLayer l;
    l.eos = builtin_layer_eos(args[k].material_id, "--layer '" + args[k].text + "'");
    l.mass_fraction = fractions[k];
    l.thermal = args[k].thermal.value_or(default_thermal);
    if (l.thermal.kind == ThermalKind::adiabatic && !l.eos.adiabatic_dT_dP)
      throw InputError("--layer '" + args[k].text + "'",
                       "material " + l.eos.name + " offers no adiabat");
    s.layers.push_back(std::move(l));
  }
  return s;
}

}  // namespace sph::icgen
