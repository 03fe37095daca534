#pragma once
// [damping]: velocity damping for settling bodies, spinning ones too (physics/damping/damping.hpp).
// Keys declared once (scene/section_keys.hpp).
namespace sph::physics {

struct DampingConfig {
  double timescale = 0;  ///< s; dv/dt -= v / timescale
  /// Hold each particle's internal energy at its initial value (du/dt = 0) while settling, so
  /// that viscous heating does not puff a body up (issue 6, --relax).
  bool hold_internal_energy = false;
  /// rad/s: damp towards the solid-body rotation at Omega about the z axis through the centre
  /// of mass (moving with it) instead of towards rest, so that a spinning body settles without
  /// losing its spin (icgen body --spin-period --relax). 0: towards rest.
  double angular_velocity = 0;
};

template <class Keys>
void declare_keys(Keys& k, DampingConfig& c) {
  k.required_positive("timescale", c.timescale, "(s)");
  k.boolean("hold_internal_energy", c.hold_internal_energy);
  k.number("angular_velocity", c.angular_velocity);
}

}  // namespace sph::physics
