#pragma once
// Plausibility of a solved profile, for messages to the user (not errors: the profile is a
// correct solution for the EOS as given).
#include <string>
#include <vector>

#include "sph/icgen/profile.hpp"

namespace sph::icgen {

/// A condensed material (one with a reference density rho_ref > 0) on its expanded (vapour)
/// branch: rho below 10% of rho_ref. The profile warns about such a layer top, and refuses a
/// power law anchored there (profile.cpp).
inline bool on_vapour_branch(double rho, double rho_ref) {
  return rho_ref > 0 && rho < 0.1 * rho_ref;
}

/// Warnings, one line each: a condensed material (one with a reference density) whose density
/// at its layer's top is below 10% of its reference density. Tillotson with u = u_cold + c_v T
/// does this to water at 300 K and 1 bar (u = c_v T = 1.26 MJ/kg lies beyond its incipient
/// vaporisation energy E_iv = 0.42 MJ/kg): the "ocean" is then a vapour-density layer.
std::vector<std::string> profile_warnings(const Profile& profile, const ProfileSpec& spec);

}  // namespace sph::icgen
