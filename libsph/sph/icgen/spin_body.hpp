#pragma once
// Particles of a spinning body (icgen body --spin-period): placed on the spherical
// equivalent's shells (body.hpp), then stretched onto the level spheroids of the rotating
// profile (spin_profile.hpp) as WoMa does with SEAGen's shells: x and y by a(s)/s, z by c(s)/s,
// s the particle's radius. The stretch keeps every spheroid's volume (a^2 c = s^3), so the mass
// between two level surfaces, and hence the density, stays the profile's. Velocities are the
// solid-body rotation Omega z x r about the z axis through the origin.
#include "sph/core/particles.hpp"
#include "sph/icgen/spin_profile.hpp"

namespace sph::icgen {

/// Stretch `body` (centred at the origin, placed by the spherical equivalent) onto the
/// spheroids and give it the solid-body velocity of `spin`.
void spin_up_body(Particles& body, const SpinProfile& spin);

/// The volume-equivalent radius s of the level spheroid through (x, y, z): the root of
/// (x^2 + y^2) / a(s)^2 + z^2 / c(s)^2 = 1 (bisection; beyond the surface, the surface's
/// axis ratios extended).
double equivalent_radius(const SpinProfile& spin, double x, double y, double z);

}  // namespace sph::icgen
