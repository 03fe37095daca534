#pragma once
// Flaws for a set of particles, material by material (flaws.hpp draws them for one body of one
// material): used by `icgen body --flaws` per body and by sphrun for initial conditions that
// have none. A material takes part when it is solid and has Weibull constants
// (eos::SolidParams weibull_k, weibull_m); the others get no flaws and never break.
#include <cstdint>
#include <string>

#include "sph/core/particles.hpp"
#include "sph/eos/materials.hpp"
#include "sph/parallel/communicator.hpp"

namespace sph::physics::fracture {

/// The seed of material `material_id`'s flaws, derived from the run's or body's `seed` by
/// SplitMix64 (Steele, Lea & Flood 2014) of seed * 1000 + id: distinct materials draw from
/// unrelated streams, and one seed reproduces every material's flaws.
std::uint64_t material_seed(std::int64_t seed, std::int64_t material_id);

/// Replaces the flaws of `p` (fields flaw_count, first_flaw_index and the pool
/// activation_thresholds, allocated if absent) by flaws drawn per material: the particles of
/// each brittle material, in ascending particle ID, with volumes m_i / rho_i (the density
/// field where allocated and positive, else the material's reference density), seeded with
/// material_seed(seed, id). Returns the number of flaws drawn. InputError (naming `where`)
/// when a volume cannot be formed or a solid has one Weibull constant without the other.
/// Over ranks (`p` this rank's share), the draw is the one of all the particles: every rank
/// gathers every particle's material, ID, mass and density once, draws them all as one
/// process would, and keeps its own particles' flaws; the count returned is the total.
std::size_t seed_flaws_by_material(Particles& p, const eos::Materials& materials, std::int64_t seed,
                                   const std::string& where,
                                   const parallel::Communicator& comm = parallel::Communicator{});

}  // namespace sph::physics::fracture
