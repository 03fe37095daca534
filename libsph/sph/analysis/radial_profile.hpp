#pragma once
// `analyze profile`: the radial profile of a snapshot about a centre, comparable to
// `icgen profile` (PRODUCT.md: CSV `r,m_enc,rho,P,T,u,material_id`, SI, centre first), with the
// mass fraction of each material (`frac_<id>`) and the shell's mass-weighted mean SPH density
// (`rho_sph`, nan without Densities) added at the end. Shells are linear in r from 0
// to r_max (default: the radius that encloses 99% of the mass, so far debris does not stretch
// the bins). r is the shell's mid radius; m_enc the mass inside its outer edge; rho the shell's
// mass over its volume; P, T, u mass-weighted means in the shell (nan when the snapshot lacks
// the field or the shell is empty); material_id the shell's most massive material. rho counts
// particles, so shells thinner than icgen's particle shells alias (a count jumps by a whole
// shell of particles); rho_sph, the density the run computed, does not.
#include <array>
#include <optional>
#include <string>

#include "sph/core/particles.hpp"

namespace sph::analysis {

enum class ProfileCentre { com, potential };

struct ProfileOptions {
  std::size_t bins = 100;
  ProfileCentre centre = ProfileCentre::com;
  std::optional<double> r_max;
};

/// The CSV text. `where` names the snapshot in messages (e.g. --center potential without
/// Potentials).
std::string radial_profile_csv(const Particles& particles, const ProfileOptions& options,
                               const std::string& where);

}  // namespace sph::analysis
