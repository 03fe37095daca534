#pragma once
// The profile options of the icgen command line (PRODUCT.md), shared by `icgen profile` and
// `icgen body <profile options>`:
//   --mass M --mass-unit earth|kg | --radius R --radius-unit km|m|earth
//   --layer MATERIAL[:MASS_FRACTION[:THERMAL]] (repeated, innermost first)
//   --surface-pressure Pa  --surface-temperature K  --thermal isothermal|power=A|adiabatic
//   --eos-table MATERIAL=PATH (repeated: tabulated materials, e.g. sesame_iron=iron.txt)
//   --profile-rows N  --tolerance X
//   --spin-period HOURS (a uniformly rotating body, spin_profile.hpp)
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sph/icgen/profile.hpp"
#include "sph/icgen/spin_profile.hpp"

namespace sph::icgen {

struct ProfileOptions {
  std::optional<double> mass;
  std::string mass_unit = "earth";
  std::optional<double> radius;
  std::string radius_unit = "km";
  std::vector<std::string> layers;
  double surface_pressure = 1.0e5;
  double surface_temperature = 300.0;
  std::string thermal = "isothermal";
  std::vector<std::string> tables;  ///< MATERIAL=PATH, for SESAME-style materials
  int rows = 1000;
  double tolerance = 1.0e-6;
  std::optional<double> spin_period_hours;  ///< absent: a non-rotating body

  /// The spin period in seconds, checked (> 0, finite); absent without --spin-period.
  std::optional<double> spin_period() const;
  /// With --spin-period, the rotating body of `spec` (spherical = solve_profile(spec)).
  std::optional<SpinProfile> solve_spin(const ProfileSpec& spec, const Profile& spherical) const;

  /// The solver's spec with real materials (profile_materials.hpp). Throws InputError naming
  /// the option and its value for bad input (unknown material, fractions, negative mass, a
  /// bad thermal spec, ...).
  ProfileSpec spec() const;
};

/// Add the options to `cmd`, bound to `options` (which must outlive the parse). Unit names
/// are checked by CLI11 (a parse error: exit 2); --mass and --radius exclude each other.
void add_profile_options(CLI::App& cmd, ProfileOptions& options);

}  // namespace sph::icgen
