#pragma once
// The static-planet check (issue 6, VALIDATION.md "Static planet"): a relaxed body evolved
// without damping (hydro Wendland C2 with the density estimate it was relaxed with + artificial
// viscosity + tree self-gravity, u evolving) must stay still. Measured per snapshot (every
// `snapshot_every` t_dyn):
//  - RMS speed about the centre-of-mass velocity over the escape speed sqrt(2 G M / R);
//  - the radius containing 90% of the mass (about the centre of mass) over its initial value;
//  - mixing at the first layer boundary r_b (the core-mantle boundary): how far the outermost
//    particle of the inner layer's material lies beyond r_b, and how far the innermost particle
//    of the outer layer's material lies inside it (m; positive = mixed across).
#include <string>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/scene/scene.hpp"

namespace sph::icgen {

struct StaticOptions {
  double duration = 10.0;       ///< t_dyn
  double snapshot_every = 1.0;  ///< t_dyn
  double eta = 1.487, cfl = 0.2, av_alpha = 1.0, av_beta = 2.0, opening_angle = 0.5;
  /// [hydro] density_estimate: use the one the body was relaxed with (relax.hpp).
  scene::DensityEstimate density_estimate = scene::DensityEstimate::interface;
  bool time_bins = false;  ///< [run] time_bins: each particle on its own step
  bool progress = false;
  std::string work_dir;  ///< empty: a temporary folder, removed afterwards
};

struct StaticSample {
  double time = 0;  ///< t_dyn
  double rms_over_vesc = 0;
  double r90_ratio = 1;     ///< r90(t) / r90(0)
  double inner_beyond = 0;  ///< m: max r of inner-layer material minus r_b
  double outer_inside = 0;  ///< m: r_b minus min r of outer-layer material
};

struct StaticReport {
  double t_dyn = 0, v_esc = 0, r90_initial = 0, boundary_radius = 0;
  std::vector<StaticSample> samples;  ///< t = 0 first
  double max_rms_over_vesc = 0, max_r90_deviation = 0;
  double max_inner_beyond = -1e300, max_outer_inside = -1e300;  ///< over t > 0
  long steps = 0;
  double wall_seconds = 0;
};

/// The sample for one state (positions, velocities, masses, material IDs).
StaticSample static_sample(const Particles& p, const Profile& profile, double r90_initial);
double radius_containing(const Particles& p, double mass_fraction);

/// Evolve `body` (relaxed, at rest) for options.duration t_dyn and measure.
StaticReport evolve_static(const Particles& body, const Profile& profile,
                           const StaticOptions& options);

}  // namespace sph::icgen
