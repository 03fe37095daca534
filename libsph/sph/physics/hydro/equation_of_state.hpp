#pragma once
// The EOS stage: pressure and sound speed of every particle from its material, density and
// internal energy (eos::Materials::state, a switch on the material, no virtual call).
#include "sph/core/particles.hpp"
#include "sph/eos/materials.hpp"

namespace sph::physics {

/// Sets pressure and sound_speed. With `track_peak_pressure` also the running maximum
/// peak_pressure: from the field's values when the particles carry it (the IC's PeakPressures
/// or a checkpoint's), else from this first pressure (the field is allocated here).
void update_equation_of_state(Particles& p, const eos::Materials& materials,
                              bool track_peak_pressure);

}  // namespace sph::physics
