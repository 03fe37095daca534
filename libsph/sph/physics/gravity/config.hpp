#pragma once
// [self_gravity]: the solver's configuration itself (gravity::GravityConfig: mode, opening
// angle, the tree's relative criterion, the fmm's accuracy, expansion order and leaf cells, G),
// read in place, plus what only the stage needs: the softening
// choice (kernel softening takes the SPH kernel's own potential, which needs [hydro]'s kernel:
// the stage resolves it, physics/gravity/self_gravity.hpp), the potential output and the
// time-step factor. Keys declared once (scene/section_keys.hpp).
#include <array>
#include <optional>
#include <string>

#include "sph/core/fields.hpp"
#include "sph/gravity/gravity.hpp"

namespace sph::physics {

/// The fields the self-gravity stage writes besides the acceleration (allocated at set-up).
inline constexpr std::array gravity_fields{Field::potential};

struct GravityConfig {
  gravity::GravityConfig solver;  ///< softening and epsilon are set by the stage
  bool kernel_softening = true;   ///< true: each particle's h; false: solver.epsilon (m)
  bool write_potential = false;
  double time_step_factor = 0.025;  ///< dt = f sqrt(eps/|a|) (SWIFT's gravity eta)
};

template <class Keys>
void declare_keys(Keys& k, GravityConfig& c) {
  k.parsed("mode", c.solver.mode, "\"tree\", \"fmm\" or \"direct\"",
           [](const std::string& t) -> std::optional<gravity::GravityMode> {
             if (t == "tree") return gravity::GravityMode::tree;
             if (t == "fmm") return gravity::GravityMode::fmm;
             if (t == "direct") return gravity::GravityMode::direct;
             return std::nullopt;
           });
  k.positive("opening_angle", c.solver.theta);
  k.number("relative_criterion", c.solver.relative_alpha);
  k.number("accuracy", c.solver.accuracy);
  k.integer("expansion_order", c.solver.order, 1, 6, "1 to 6 (the fmm's expansion order)");
  k.integer("leaf_cell_size", c.solver.fmm_leaf_size, 1, 1 << 20,
            "1 to 1048576 (particles in the fmm's leaf cells)");
  // "kernel", or a fixed softening length in m.
  k.length_or_word("softening", c.solver.epsilon, "kernel", c.kernel_softening);
  k.positive("gravitational_constant", c.solver.G);
  k.boolean("write_potential", c.write_potential);
  k.positive("time_step_factor", c.time_step_factor);
}

}  // namespace sph::physics
