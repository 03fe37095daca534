#pragma once
// [fracture]: brittle tensile failure of solids after Grady & Kipp (1980) with explicit Weibull
// flaws (Benz & Asphaug 1994, 1995; issue 21). Each solid particle with flaws (flaws.hpp,
// seeded by `icgen --flaws` or at run start) activates them as its local tensile strain passes
// their thresholds; each active flaw grows a crack at 0.4 c_L across the particle; the damage
// D in [0, 1] takes tension from the pressure and the deviatoric stress from the stress force
// (von Mises), or moves the Collins yield to its damaged branch. Needs [strength]. Keys
// declared once (scene/section_keys.hpp).
#include <array>
#include <cstdint>
#include <limits>

#include "sph/core/fields.hpp"

namespace sph::physics {

struct FractureConfig {
  /// Seed of the flaws drawn at run start for initial conditions without them
  /// (ActivationThresholds); a seed per material, derived from this one (fracture.hpp).
  std::int64_t seed = 1;
  /// dt <= damage_change / (dD^(1/3)/dt): D^(1/3) grows by at most this much per step, so
  /// that a crack crossing its particle (0 -> 1) takes at least 1/damage_change steps.
  double damage_change = 0.1;
};

template <class Keys>
void declare_keys(Keys& k, FractureConfig& c) {
  k.integer("seed", c.seed, 0, std::numeric_limits<long>::max(), "a non-negative integer");
  k.positive("damage_change", c.damage_change);
}

/// The fields the fracture stage reads or writes (the flaws themselves come from the initial
/// conditions or from seeding at run start).
inline constexpr std::array fracture_fields{Field::damage_cuberoot,
                                            Field::damage_cuberoot_rate,
                                            Field::damage_cuberoot_half,
                                            Field::damage,
                                            Field::flaw_count,
                                            Field::first_flaw_index,
                                            Field::activation_thresholds,
                                            Field::active_flaw_count};
/// The values whose rates it sets.
inline constexpr std::array fracture_evolved{Field::damage_cuberoot};

}  // namespace sph::physics
