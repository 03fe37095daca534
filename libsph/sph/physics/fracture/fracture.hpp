#pragma once
// [fracture]'s stage (config.hpp): each step, per solid particle with flaws (no neighbour walk),
//   eps   = sigma_max / ((1 - D) E)          local tensile strain (damage.hpp)
//   n_act = max(n_act, #thresholds <= eps)   flaws, once activated, stay active (BA94 sec. 2:
//                                            an activated crack grows at constant speed)
//   d(D^(1/3))/dt = n_act c_g / H            c_g = 0.4 c_L with the damaged shear modulus,
//                                            H the kernel support (miluphcuda's R_s)
// until D reaches its cap n_act / n_flaws (BA95). The damage acts on the stresses the forces
// use: tension is taken from the pressure, P -> (1 - D) P for P < 0 (BA94 eq. 11; the P >= 0
// floor is the limit D = 1), and, with the von Mises yield, the deviatoric stress the stress
// force sees is (1 - D) S (physics/strength); with Collins et al. the yield moves to the
// damaged (friction) branch instead, which still holds shear under pressure.
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"
#include "sph/physics/fracture/config.hpp"
#include "sph/physics/strength/config.hpp"
#include "sph/physics/strength/solid_materials.hpp"

namespace sph::physics {

struct FractureStats {
  std::size_t damaging = 0;  ///< particles whose damage grows this step
};

/// Takes tension from damaged matter: P -> (1 - D) P where P < 0, for every particle (after
/// the EOS, which sets P for all, active or not).
void damage_pressure(Particles& p);

/// The damage rates (damage_cuberoot_rate) and activated flaw counts of the active solid
/// particles (`active` empty: all), from their stress, pressure (already damaged), density,
/// sound speed and smoothing length. `damage_time_step` (one per particle, or empty) gets each
/// active particle's damage criterion, infinity where nothing grows.
FractureStats compute_fracture(Particles& p, const SolidMaterials& solids,
                               const StrengthConfig& strength, const FractureConfig& config,
                               double kernel_gamma, std::span<const std::uint8_t> active,
                               std::span<double> damage_time_step);

/// Holds D^(1/3) (`cuberoot`: damage_cuberoot or its half-step copy) in [0, (n_act /
/// n_flaws)^(1/3)] for the `selected` particles (empty: all); with the value itself, also
/// sets damage = (D^(1/3))^3. The cap only rises (n_act never falls), so this never undoes
/// damage.
void limit_damage(Particles& p, Field cuberoot, std::span<const std::uint8_t> selected = {});

/// The factor on S in the stress force: 1 - D with the von Mises yield, 1 with Collins et al.
/// (whose damaged branch carries the damage) or without fracture.
inline double stress_damage_factor(YieldModel model, double damage) {
  return model == YieldModel::von_mises ? 1.0 - damage : 1.0;
}

}  // namespace sph::physics
