#pragma once
// [strength]: the deviatoric stress of solids in the momentum and energy equations, its rate,
// and the yield limit (issue 21). With sigma = -P I + S the hydro force loop
// (physics/hydro/forces.hpp) already carries the -P I part; this stage adds the S part in the
// same grad-h pair form (Gray, Monaghan & Swift 2001, eqs. 13-14 with the Omega terms of
// Springel & Hernquist 2002):
//   dv_i/dt += sum_j m_j [ S_i/(Omega_i rho_i^2) grad_i W_ij(h_i) + S_j/(Omega_j rho_j^2)
//                          grad_i W_ij(h_j) ]
//   du_i/dt -= S_i/(Omega_i rho_i^2) : sum_j m_j v_ij (x) grad_i W_ij(h_i)
//            = S_i : L_i / (Omega_i rho_i)
// over pairs of solid particles only (a fluid neighbour neither feels nor exerts shear stress),
// so momentum and energy are conserved pair by pair, and with S = 0 every hydro result is
// unchanged bit for bit. On a global step the work is staged with S (not in
// internal_energy_rate): u gains dt S_mid : L_i / (Omega_i rho_i) with the step's own velocity
// gradient. Before
// it, on the correction's walk: the velocity gradient of each solid from its solid neighbours
// (corrected, pair_terms.hpp) and S over the step; on the force's walk the signal velocity with the
// longitudinal sound speed. Each i sums its own candidates in candidate order: the result does not
// depend on the thread count.
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"
#include "sph/physics/halo_sync.hpp"
#include "sph/physics/hydro/config.hpp"
#include "sph/physics/strength/config.hpp"
#include "sph/physics/strength/solid_materials.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::physics {

struct StrengthStats {
  std::size_t pairs = 0;        ///< solid-solid pairs summed
  std::size_t uncorrected = 0;  ///< solid particles whose moment matrix was near singular
};

/// Adds the deviatoric-stress terms to acceleration and internal_energy_rate, sets
/// deviatoric_stress_rate (zero for fluids) and raises signal_velocity to the solid pairs'
/// c_L,i + c_L,j - 3 min(0, v_ij . r_hat). `stress_time_step` (one entry per particle, or
/// empty) gets each active particle's stress-change criterion (infinity for fluids).
/// Run after compute_hydro_forces on the same search (its supports are the converged h).
/// `active` (empty: all): only these particles get rates.
/// S is staged (core/fields.hpp): `step_length` (one per particle; empty or 0: none) is the
/// step each active solid has just taken; S is then advanced over it from its beginning
/// (deviatoric_stress_half) with the half-step velocities (objective_stress_update), limited
/// to the yield surface (its plastic strain counted) and only then used by the force; the
/// rate left in deviatoric_stress_rate is the Jaumann rate at the step's middle. The stress's
/// work over the step, dt (S_b + S)/2 : L / (Omega rho), is added to internal_energy and its
/// half-step copy (the closing kick keeps it); internal_energy_rate gets none of it (only the
/// artificial stress's heating). Without `staged_work` (time bins) the work goes into
/// internal_energy_rate instead, with the current velocities: with neighbours in shorter
/// bins, whose half-step velocities changed within the step, the staged work took the
/// 0.5 m plate's energy error from 4.6e-3 to 4e-2 over 4 periods.
/// Over MPI ranks (`sync`; `active` marks the owned particles): the halos' correction
/// matrices, gains, staged S and artificial stress come from their owners between the
/// passes, so that the owned particles' results are a one-process run's bit for bit.
StrengthStats compute_strength(Particles& p, tree::NeighbourSearch& search,
                               const StrengthConfig& config, const SolidMaterials& solids,
                               const HydroConfig& hydro, int dimension,
                               std::span<const std::uint8_t> active,
                               std::span<double> stress_time_step,
                               std::span<const double> step_length = {}, bool staged_work = true,
                               const HaloSync* sync = nullptr);

/// The particle's yield strength (Pa): von Mises Y0 or Collins et al. (2004) at pressure P,
/// softened towards the melt energy; damage D in [0, 1].
double yield_strength(const SolidEntry& solid, YieldModel model, double P, double u, double damage);

/// Brings every solid particle's `stress` (Field::deviatoric_stress or its half-step copy)
/// back onto or inside its yield surface (config.yield_scaling); fluids' S is set to 0.
/// `selected` (empty: all): only these particles. Reads pressure, internal_energy and
/// material_id. With `record_plastic_strain` (the closing kicks, whose S is the step's result,
/// not a prediction) each cut adds its equivalent plastic strain to plastic_strain:
/// (sqrt(3 J2) before - after)/(3 G), the strain a von Mises solid yields to relax that stress
/// (radial return; Wilkins 1964).
void limit_stress(Particles& p, Field stress, const StrengthConfig& config,
                  const SolidMaterials& solids, std::span<const std::uint8_t> selected = {},
                  bool record_plastic_strain = false);

}  // namespace sph::physics
