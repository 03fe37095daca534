#pragma once
// Particles of a spinning body (icgen body --spin-period): placed on the spherical
// equivalent's shells (body.hpp), then moved onto the level spheroids of the rotating profile
// (spin_profile.hpp): a particle at radius s and direction n goes to (a n_x', a n_y', c n_z'),
// a = a(s), c = c(s), keeping its azimuth. Every spheroid keeps its volume (a^2 c = s^3), so
// the mass between two levels stays the profile's. But neighbouring levels are not similar
// (the flattening grows outward), so the layer between them is thicker at the equator than a
// plain stretch (n' = n) assumes: per unit s and solid angle it holds
// rho a^2 c [(a'/a) sin^2 theta + (c'/c) cos^2 theta], not rho s^2. The polar angle is
// therefore redistributed to that weight (n_z' from the inverse of its cumulative
// distribution). Without it the 5 h Earth's moment flattening came out 0.059 against the
// profile's 0.066, and relaxation "flattened" the body by 13% to what the profile says.
// Velocities are the solid-body rotation Omega z x r about the z axis through the origin.
#include "sph/core/particles.hpp"
#include "sph/icgen/spin_profile.hpp"

namespace sph::icgen {

/// Stretch `body` (centred at the origin, placed by the spherical equivalent) onto the
/// spheroids and give it the solid-body velocity of `spin`.
void spin_up_body(Particles& body, const SpinProfile& spin);

/// Velocities of solid-body rotation Omega z x r about the z axis through the origin:
/// (-Omega y, Omega x, 0).
void set_solid_body_rotation(Particles& body, double omega);

/// The volume-equivalent radius s of the level spheroid through (x, y, z): the root of
/// (x^2 + y^2) / a(s)^2 + z^2 / c(s)^2 = 1 (bisection; beyond the surface, the surface's
/// axis ratios extended).
double equivalent_radius(const SpinProfile& spin, double x, double y, double z);

}  // namespace sph::icgen
