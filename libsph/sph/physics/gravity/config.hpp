#pragma once
// [self_gravity]: the scene's choice of gravity solver and softening (the stage maps it onto
// gravity::GravityConfig, physics/gravity/self_gravity.hpp). Keys declared once
// (scene/section_keys.hpp).
#include <string>

#include "sph/core/constants.hpp"

namespace sph::physics {

struct GravityConfig {
  std::string mode = "tree";  ///< tree | direct
  double opening_angle = 0.5;
  double relative_criterion = 0;  ///< 0: geometric only
  bool kernel_softening = true;   ///< true: each particle's h; false: fixed_softening
  double fixed_softening = 0;     ///< m
  double gravitational_constant = constants::G;
  bool write_potential = false;
  double time_step_factor = 0.025;  ///< dt = f sqrt(eps/|a|) (SWIFT's gravity eta)
};

template <class Keys>
void declare_keys(Keys& k, GravityConfig& c) {
  k.word("mode", c.mode, {"tree", "direct"});
  k.positive("opening_angle", c.opening_angle);
  k.number("relative_criterion", c.relative_criterion);
  // "kernel", or a fixed softening length in m.
  k.length_or_word("softening", c.fixed_softening, "kernel", c.kernel_softening);
  k.positive("gravitational_constant", c.gravitational_constant);
  k.boolean("write_potential", c.write_potential);
  k.positive("time_step_factor", c.time_step_factor);
}

}  // namespace sph::physics
