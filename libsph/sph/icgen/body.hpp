#pragma once
// A body of equal-mass SPH particles that follows a hydrostatic profile (profile.hpp), placed
// in nested spherical shells by the stretched equal-area method of Kegerreis et al. (2019,
// MNRAS 487, 5029; SEAGen), what `icgen body` does before any relaxation:
//  - each layer gets N_L = round(M_L / m) particles of mass M_L / N_L (m = M / N), so that
//    every layer's mass is exact and particle masses differ between layers by at most
//    1 / (2 N_L) (SEAGen too adjusts the particle mass per layer);
//  - each layer is cut into K shells of thickness about the local spacing s = (m / rho)^(1/3):
//    boundaries at equal steps of n(r) = int dr / s(r) (K = round(n(top)), so shells fill the
//    layer exactly and never straddle a layer boundary), each boundary moved to the radius
//    that encloses an integer number of particles (shell k holds C_k - C_(k-1) particles,
//    C_k = round(mass below the boundary / m_L));
//  - a shell's particles lie at the radius that halves the shell's mass (so the mass inside
//    any particle radius is the profile's m_enc there, to round-off), on the SEA partition of
//    the sphere (shells.hpp), rotated at random; a central ball of one particle is a particle
//    at the centre;
//  - each particle gets rho, u, P and the material of its layer from the profile at its
//    radius, zero velocity, h = eta (m / rho)^(1/3) and an ID from 1, innermost first.
#include <cstdint>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/icgen/profile.hpp"

namespace sph::icgen {

/// /Parameters keys that `icgen body` writes and `icgen impact` reads: the profile's radius and
/// mass (SI), so that contact is at the bodies' surfaces, not at their outermost particles.
inline constexpr const char* body_radius_key = "body:radius";
inline constexpr const char* body_mass_key = "body:mass";
/// A spinning body's period (s) about its spin axis (`body:spin_axis`, a unit vector "x y z";
/// z as icgen body makes it): icgen impact turns the axis with the body.
inline constexpr const char* body_spin_period_key = "body:spin_period";
inline constexpr const char* body_spin_axis_key = "body:spin_axis";

struct BodyOptions {
  std::size_t particles = 0;  ///< requested number (the result is within about L/2 of it)
  double eta = 1.487;         ///< h = eta (m / rho)^(1/3) (Wendland C2: ~100 neighbours)
  std::uint64_t seed = 1;     ///< for the shells' random rotations (same seed, same body)
};

struct BodyShell {
  int layer = 0;
  double r_inner = 0, r_outer = 0;  ///< boundaries: each encloses a whole number of particles
  double r = 0;                     ///< the particles' radius (halves the shell's mass)
  std::size_t count = 0;
  std::size_t first = 0;  ///< index of its first particle
  double particle_mass = 0;
};

struct BodyLayout {
  std::vector<BodyShell> shells;             ///< innermost first
  std::vector<std::size_t> layer_particles;  ///< N_L
  std::vector<double> layer_particle_mass;   ///< M_L / N_L
  std::size_t particles = 0;
};

/// The shells alone (cheap). Throws InputError("--particles", ...) for fewer particles than
/// layers or fewer than 1.
BodyLayout plan_body_shells(const Profile& profile, std::size_t particles);

/// Fill the shells with particles (position, velocity, mass, smoothing_length,
/// internal_energy, density, pressure, particle_id, material_id). OpenMP over shells; the
/// result does not depend on the thread count.
Particles place_body(const Profile& profile, const BodyLayout& layout, const BodyOptions& options);
Particles place_body(const Profile& profile, const BodyOptions& options);

}  // namespace sph::icgen
