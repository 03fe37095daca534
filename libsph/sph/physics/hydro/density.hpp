#pragma once
// Density by kernel summation (seed eq. 14) with the smoothing length solved per particle
// together with it: rho_i = sum_j m_j W(r_ij, h_i) and h_i = eta (m_i/rho_i)^(1/d)
// (Springel & Hernquist 2002, eq. 5-6; Price 2012, sec. 3.2), by Newton-Raphson on
// f(h) = rho_sum(h) - m (eta/h)^d. Also the grad-h term
//   Omega_i = 1 + h_i/(d rho_i) sum_j m_j dW_ij/dh      (Price 2012, eq. 47, d = dimension)
// and the velocity divergence and curl that the Balsara switch needs.
#include <cstddef>
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"
#include "sph/physics/halo_sync.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::physics {

struct DensityStats {
  std::size_t passes = 0;          ///< tree walks needed (1 unless some h outgrew the search)
  std::size_t max_iterations = 0;  ///< most Newton iterations of any particle
  std::size_t pairs = 0;           ///< kernel evaluations at convergence (interactions)
  std::size_t clamped = 0;         ///< particles held at h_min or h_max
  /// Particles whose Omega fell outside (0.2, inf) and was replaced by 1: their force is then
  /// not the exact gradient of the density sum, so energy is not conserved exactly.
  std::size_t omega_floored = 0;
  // density_estimate = "interface" (interface.hpp):
  std::size_t interface_particles = 0;      ///< with a neighbour of another material
  std::size_t interface_sweeps = 0;         ///< Jacobi sweeps done
  double interface_change = 0;              ///< largest relative change in the last sweep
  std::size_t interface_floored = 0;        ///< particles whose 1 - F_i was floored
  std::size_t interface_omega_floored = 0;  ///< their Omega replaced by 1 (as omega_floored)
};

/// Computes density, smoothing_length, grad_h, velocity_divergence, velocity_curl and
/// neighbour_count (all required on `p`) for every particle. `search` is rebuilt here.
/// With fixed_h the smoothing lengths are kept and Omega = 1 (no h-rho coupling).
/// With config.density_estimate = interface, `p` needs material IDs too, and the density of
/// particles near another material is the interface estimate (interface.hpp); h, grad_h and
/// the velocity derivatives are those of the standard estimate either way.
/// `active` (one entry per particle; empty: all): only the particles marked non-zero are
/// solved, their neighbours as they are (positions, masses; h for the search); the fields of
/// the others are left untouched. An active particle's results are bit for bit those of a
/// solve of all (each sums its own neighbours in candidate order): the base of individual
/// time steps.
/// With config.density_estimate = continuity, density is a staged value (core/fields.hpp):
/// each active particle with a step step_length[i] > 0 gets rho = rho_b exp(dt_i R_i / rho_b)
/// from its step's beginning rho_b (density_half), with R_i = sum_j m_j v_ij . grad_i W_ij
/// from the half-step velocities at the step's middle, x_ij - (dt_i/2) v_ij (the exponential:
/// exact for a uniform divergence, and never negative); density_rate = R_i. Without a step
/// (empty, or 0: a run's first call) rho stays and R_i is that of the current velocities.
/// `defer_interface`: the interface estimate's sweeps are left to interface_sweeps_over_ranks
/// (the densities are then the standard estimate's until it runs).
DensityStats compute_density(Particles& p, tree::NeighbourSearch& search,
                             const scene::HydroConfig& config, int dimension,
                             std::span<const std::uint8_t> active = {},
                             std::span<const double> step_length = {},
                             bool defer_interface = false);

/// The interface estimate's sweeps of the last compute_density(..., defer_interface = true)
/// on this thread, over ranks (each sweep reads its foreign neighbours' densities of the
/// previous sweep, halos among them): the halos' densities refreshed before the first sweep and
/// after each, the sweeps stopped when the largest change over every rank is below the tolerance;
/// the owned particles' densities and Omega equal a one-process solve's bit for bit. Adds to
/// `stats`' interface counts. Collective.
void interface_sweeps_over_ranks(Particles& p, const scene::HydroConfig& config, int dimension,
                                 const HaloSync& sync, DensityStats& stats);

}  // namespace sph::physics
