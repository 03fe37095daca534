#include "sph/icgen/profile_options.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/eos/material_ids.hpp"
#include "sph/eos/materials.hpp"
#include "sph/icgen/profile_args.hpp"
#include "sph/icgen/profile_materials.hpp"

namespace sph::icgen {
namespace {

double positive(double x, const char* option) {
  if (!(x > 0) || !std::isfinite(x))
    throw InputError(option, "must be a positive number, got " + format_number(x));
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
  cmd.add_option("--eos-table", o.tables,
                 "MATERIAL=PATH: the table of a tabulated material (SWIFT/WoMa SESAME-style "
                 "file, e.g. sesame_iron=SESAME_iron_2140.txt), repeated; relative paths from "
                 "the working folder");
  cmd.add_option("--profile-rows", o.rows, "about this many rows in the profile (>= 16)");
  cmd.add_option("--tolerance", o.tolerance,
                 "relative accuracy of the root: mass left at the centre |m(0)|/M");
  cmd.add_option("--spin-period", o.spin_period_hours,
                 "hours: a uniformly rotating body about z, its layers equipotential spheroids "
                 "(WoMa's spinning-planet method)");
}

std::optional<double> ProfileOptions::spin_period() const {
  if (!spin_period_hours) return std::nullopt;
  return positive(*spin_period_hours, "--spin-period") * 3600.0;
}

std::optional<SpinProfile> ProfileOptions::solve_spin(const ProfileSpec& spec,
                                                      const Profile& spherical) const {
  const auto period = spin_period();
  if (!period) return std::nullopt;
  SpinOptions o;
  o.period = *period;
  return solve_spin_profile(spec, spherical, o);
}

ProfileSpec ProfileOptions::spec() const {
  ProfileSpec s;
  if (!mass && !radius) throw UsageError("give --mass or --radius");
  if (mass) {
    s.mass = positive(*mass, "--mass") * (mass_unit == "earth" ? constants::earth_mass : 1.0);
  } else {
    const double unit = radius_unit == "km"      ? 1e3
                        : radius_unit == "earth" ? constants::earth_radius
                                                 : 1.0;
    s.radius = positive(*radius, "--radius") * unit;
  }
  s.surface_pressure = positive(surface_pressure, "--surface-pressure");
  s.surface_temperature = positive(surface_temperature, "--surface-temperature");
  if (!(tolerance >= 1e-12 && tolerance <= 1e-2))
    throw InputError("--tolerance", "must be in [1e-12, 1e-2], got " + format_number(tolerance));
  if (rows < 16 || rows > 10000000)
    throw InputError("--profile-rows", "must be in [16, 1e7], got " + std::to_string(rows));
  s.tolerance = tolerance;
  s.rows = rows;
  const Thermal default_thermal = parse_thermal(thermal, "--thermal");
  // Materials: the built-ins (ideal gas, Tillotson), plus the tables given.
  eos::Materials materials = eos::Materials::with_builtins();
  for (const auto& t : tables) {
    const std::string where = "--eos-table '" + t + "'";
    const auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == t.size())
      throw InputError(where, "is not MATERIAL=PATH");
    const auto id = eos::material_id_from_string(t.substr(0, eq));
    if (!id) throw InputError(where, "unknown material '" + t.substr(0, eq) + "'");
    materials.configure(*id, {{"table", t.substr(eq + 1)}}, where, std::filesystem::current_path());
  }
  std::vector<LayerArg> args;
  for (const auto& text : layers) args.push_back(parse_layer_arg(text, "--layer"));
  const std::vector<double> fractions = resolve_mass_fractions(args, "--layer");
  for (std::size_t k = 0; k < args.size(); ++k) {
    ProfileLayer l;
    const int id = args[k].material_id;
    if (!materials.has(id))
      throw InputError("--layer '" + args[k].text + "'",
                       "material " + eos::material_name(id) + " (ID " + std::to_string(id) +
                           ") has no equation of state here: give its table with --eos-table " +
                           eos::material_name(id) + "=PATH");
    l.eos = layer_eos_from_material(materials.material(id));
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
