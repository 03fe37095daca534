#pragma once
// A profile as text: the CSV table and the JSON summary of `icgen profile` (PRODUCT.md,
// "Output formats": column and key names are a contract; columns and keys may be added at the
// end, never renamed).
#include <string>

#include "sph/icgen/profile.hpp"
#include "sph/icgen/spin_profile.hpp"

namespace sph::icgen {

/// Header `r,m_enc,rho,P,T,u,material_id`, then one row per profile point, centre first, SI,
/// 15 significant digits (the contract asks for at least 10).
std::string profile_csv(const Profile& profile);

/// JSON object with the contract keys mass, radius, layer_radii, P_center, rho_center,
/// T_center, P_boundaries (pressure at each layer's outer radius, innermost first),
/// moment_of_inertia_factor, tolerance (the requested |m(0)|/M), and after them:
/// T_boundaries, centre_mass_residual (achieved |m(0)|/M), ode_relative_tolerance,
/// ode_absolute_tolerance, root_iterations, surface_pressure, surface_temperature, rows, and
/// layers [{material, material_id, mass_fraction, thermal, outer_radius}]. SI, 17 digits.
std::string profile_summary_json(const Profile& profile, const ProfileSpec& spec);

/// A spinning body's table: the spherical-equivalent rows (r is the level surface's
/// volume-equivalent radius) with two columns added at the end, `r_equatorial,r_polar`.
std::string spin_profile_csv(const SpinProfile& profile);

/// The summary of the spherical equivalent (radius and layer_radii volume-equivalent), then
/// spin_period (s), angular_velocity, equatorial_radius, polar_radius, flattening, J2,
/// polar_moment_of_inertia, angular_momentum, layer_equatorial_radii, layer_polar_radii,
/// spin_iterations, spin_potential_mismatch.
std::string spin_profile_summary_json(const SpinProfile& profile, const ProfileSpec& spec);

/// One line for standard error: `PROGRAM: spinning about z with period ... h: equatorial
/// radius, polar radius, flattening, J2, L (iterations, potential mismatch)`.
std::string spin_summary_line(const SpinProfile& profile, const std::string& program);

}  // namespace sph::icgen
