#pragma once
// Hydrodynamic accelerations and heating in the grad-h form (Springel & Hernquist 2002,
// eq. 7; Price 2012, eq. 62-63), the seed's eqs. 12-13 with the Omega terms:
//   dv_i/dt = -sum_j m_j [ P_i/(Omega_i rho_i^2) grad_i W_ij(h_i)
//                        + P_j/(Omega_j rho_j^2) grad_i W_ij(h_j) + Pi_ij grad_i W_ij ]
//   du_i/dt =  P_i/(Omega_i rho_i^2) sum_j m_j v_ij . grad_i W_ij(h_i)
//            + 1/2 sum_j m_j Pi_ij v_ij . grad_i W_ij     (+ conductivity)
// with the symmetrised gradient for the viscous terms. With [hydro] density_estimate =
// "interface", pairs of different materials take P_i/(Omega_i rho_i rho_j) and
// P_j/(Omega_j rho_i rho_j) in place of the rho^-2 factors (interface.hpp), in the force and in
// du/dt alike. Each i sums over its own candidates
// (no write to j), so threads never race and the result does not depend on thread count.
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::physics {

struct ForceConfig {
  const scene::HydroConfig* hydro = nullptr;
  const scene::ArtificialViscosityConfig* viscosity = nullptr;        ///< null: none
  const scene::ArtificialConductivityConfig* conductivity = nullptr;  ///< null: none
  int dimension = 3;
  /// One entry per particle (empty: all): only the particles marked non-zero get their rates;
  /// the others' are left untouched. An active particle's rates are bit for bit those of a
  /// pass over all (each sums its own neighbours): the base of individual time steps.
  std::span<const std::uint8_t> active;
};

struct ForceStats {
  std::size_t pairs = 0;
};

/// Adds to acceleration and internal_energy_rate (sets them: callers add gravity etc. after)
/// and sets signal_velocity. Needs density, pressure, sound_speed, grad_h, velocity (the
/// predicted one), velocity_divergence and velocity_curl. The search must have been built in
/// this step (compute_density does); it is re-supported with the converged h here.
ForceStats compute_hydro_forces(Particles& p, tree::NeighbourSearch& search,
                                const ForceConfig& config);

}  // namespace sph::physics
