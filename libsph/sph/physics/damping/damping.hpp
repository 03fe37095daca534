#pragma once
// Velocity damping for settling bodies (icgen body --relax): dv/dt -= v / timescale, and
// optionally du/dt = 0 so that viscous heating does not puff a settling body up (issue 6).
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/scene/scene.hpp"

namespace sph::physics {

/// Adds -(v - V - Omega z x (r - c))/timescale to acceleration (c, V: the centre of mass and
/// its velocity; Omega = config.angular_velocity; with Omega = 0, -v/timescale: towards rest); with
/// hold_internal_energy sets internal_energy_rate to 0 (when the particles carry it). `active`
/// (empty: all): only these particles. Over MPI ranks c and V are summed over the particles
/// `counted` marks (this rank's own; empty: all) and over the ranks of `comm` (collective).
void apply_damping(Particles& p, const scene::DampingConfig& config,
                   std::span<const std::uint8_t> active = {},
                   std::span<const std::uint8_t> counted = {},
                   const parallel::Communicator& comm = parallel::Communicator{});

}  // namespace sph::physics
