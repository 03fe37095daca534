#pragma once
// Settling a placed body (`icgen body --relax`, issue 6): the SEA placement (body.hpp) is
// already close to hydrostatic equilibrium, but SPH's own density differs from the profile at
// the free surface and across the core-mantle density jump, where the kernel smooths over its
// support H. Relaxation lets libsph find its own equilibrium there:
//   hydro (Wendland C2, eta of the body) + artificial viscosity + self-gravity (tree, kernel
//   softening) + velocity damping dv/dt = -v / tau with u held at each particle's profile value
//   (damping.hold_internal_energy: viscous heating would otherwise puff the body up),
// for relax_time dynamical times t_dyn = sqrt(R^3 / (G M)), through integrator::run_scene on a
// scene built here, in a temporary folder removed afterwards. Then velocities are set to zero
// and the centre of mass moved to the origin.
//
// Why these defaults. A damped mode x'' + x'/tau + w^2 x = 0 decays at rate 1/(2 tau) when it is
// under-damped (w > 1/(2 tau): the particle-scale noise) and at about w^2 tau when over-damped
// (the slow global modes). The fundamental radial and l = 2 modes of a planet have
// w ~ 1 / t_dyn, so tau = 0.5 t_dyn damps them about critically, at rate ~1 / t_dyn, and the
// noise at rate 1 / t_dyn as well; 8 t_dyn then reduces both by ~e^-8 from the placement's
// percent-level imbalance. SWIFT's settling runs for an Earth-mass body last ~12 t_dyn
// (VALIDATION.md), without SEA's head start.
//
// The density estimate is [hydro] density_estimate = "interface" by default
// (physics/hydro/interface.hpp): across the core-mantle boundary a neighbour of the other
// material counts by its volume, not its mass, so the boundary is not smoothed over a kernel.
// A body relaxed so is in equilibrium for that scheme: evolve it with the same one
// (samples/giant-impact/scene.toml does).
//
// Quality: the relax criterion (PRODUCT.md, the product decision of issue 6), measured and
// reported, never enforced here:
//  - density: per shell of the body's SEA layout (plan_body_shells: each layer cut into shells
//    about one particle spacing thick, boundaries r_inner < r <= r_outer that enclose whole
//    numbers of particles and never straddle a layer boundary), the mean SPH density of the
//    particles whose radius about the centre of mass lies in the shell (a particle beyond the
//    last boundary counts in the outermost shell) against the mean profile density at those
//    radii, each on its own material's side of a layer boundary. Every shell more than one
//    kernel support H (its particles' mean) from the free surface and from every layer
//    boundary ("interior") must be within 1%. The shells within H of the surface are listed
//    apart with their deviation: standard SPH's known deficit at a free surface (Kegerreis et
//    al. 2019 show the same), not a failure; those within H of a layer boundary are listed
//    apart too. "SPH density" is the density the run's scheme gives (the snapshot's
//    Densities): the interface estimate by default; the report also gives the standard kernel
//    sum on the same particles.
//  - stillness: the RMS speed at the end of settling below 1% of the escape speed
//    sqrt(2 G M / R), or of the body's mass-weighted mean sound speed when that is larger (a
//    body held up by pressure rather than gravity: 5 m/s escape speed against 1.7 km/s sound
//    speed for a 5 km ice body, and the particle noise settling leaves scales with c).
// The older count over every shell but the outermost stays in the report ("placed:" and
// "relaxed:" lines) for comparison.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/spin_profile.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/scene/scene.hpp"

namespace sph::icgen {

struct RelaxOptions {
  double relax_time = 8.0;               ///< in dynamical times t_dyn = sqrt(R^3 / (G M))
  double damping_timescale = 0.5;        ///< tau, in t_dyn
  double eta = 1.487;                    ///< h = eta (m / rho)^(1/3), as placed
  double cfl = 0.2;                      ///< SWIFT's planetary settling value (VALIDATION.md)
  double av_alpha = 1.0, av_beta = 2.0;  ///< Monaghan (1992), Balsara on (sphrun's defaults)
  double opening_angle = 0.5;
  double rms_criterion = 0.01;      ///< RMS speed / v_esc (or / mean c, pressure-supported)
  double density_criterion = 0.01;  ///< |mean SPH density / profile - 1| per interior shell
  /// [hydro] density_estimate of the settling run (interface.hpp).
  scene::DensityEstimate density_estimate = scene::DensityEstimate::interface;
  bool progress = true;  ///< sphrun-style progress lines on standard error
  std::string work_dir;  ///< empty: a fresh folder under the system's temp path
  /// A spinning body (spin_body.hpp): settled with damping towards its solid-body rotation,
  /// judged by its speed in the rotating frame and by shells of equal volume-equivalent radius
  /// on its level spheroids, and left rotating. Null: a body at rest.
  const SpinProfile* spin = nullptr;
};

/// Where a shell sits for the relax criterion: more than H from the surface and every layer
/// boundary, within H of the surface (the outermost shell always), or within H of a layer
/// boundary.
enum class ShellZone { interior, near_surface, near_boundary };

struct ShellQuality {
  std::size_t shells_checked = 0;    ///< every shell holding particles, but the outermost
  std::size_t shells_within = 0;     ///< of those, mean SPH density within the criterion
  std::size_t interior_checked = 0;  ///< shells farther than one kernel support H from the
  std::size_t interior_within = 0;   ///< surface and every layer boundary
  double worst_error = 0;            ///< signed mean density error of the worst shell
  double worst_radius = 0;           ///< its particles' radius, m
  int worst_layer = 0;
  /// The worst interior shell: signed error, radius (m), layer.
  double interior_worst_error = 0, interior_worst_radius = 0;
  int interior_worst_layer = 0;
  /// Per shell holding particles (the outermost included), innermost first: its particles'
  /// mean radius (m), layer, signed error, number of particles, zone.
  std::vector<double> radius, error;
  std::vector<int> layer;
  std::vector<std::size_t> count;
  std::vector<ShellZone> zone;
  /// Every interior shell within the criterion (and at least one interior shell).
  bool interior_met() const { return interior_checked > 0 && interior_within == interior_checked; }
  double fraction() const {
    return shells_checked ? static_cast<double>(shells_within) / static_cast<double>(shells_checked)
                          : 0.0;
  }
  double interior_fraction() const {
    return interior_checked
               ? static_cast<double>(interior_within) / static_cast<double>(interior_checked)
               : 0.0;
  }
};

struct RelaxReport {
  double t_dyn = 0, v_esc = 0;   ///< s, m/s
  double relax_time = 0;         ///< simulated, s
  double damping_timescale = 0;  ///< s
  double rms_speed = 0;          ///< m/s, at the end of settling (before zeroing; a spinning
                                 ///< body's in its rotating frame)
  double sound_speed = 0;        ///< m/s, mass-weighted mean at the end of settling (0: not known)
  std::vector<double> rms_history;  ///< RMS speed / v_esc after each t_dyn of settling
  ShellQuality before, after;       ///< placed and relaxed, with the settling run's estimate
  /// Relaxed, with the standard kernel sum rho = sum_j m_j W_ij on the same particles (equal to
  /// `after` when the run used the standard estimate).
  ShellQuality after_standard_sum;
  double wall_seconds = 0;
  long steps = 0;
  double particle_steps = 0;
  double rms_over_vesc() const { return v_esc > 0 ? rms_speed / v_esc : 0.0; }
  double rms_over_sound_speed() const { return sound_speed > 0 ? rms_speed / sound_speed : 0.0; }
  /// Held up by pressure rather than gravity: the mean sound speed exceeds the escape speed.
  bool pressure_supported() const { return sound_speed > v_esc; }
  /// The speed stillness is judged by: v_esc, or the mean sound speed if pressure-supported.
  double rms_scale() const { return pressure_supported() ? sound_speed : v_esc; }
  /// The relax criterion's two parts (relax.hpp) and the whole.
  bool rms_met = false, density_met = false;
  bool criterion_met() const { return rms_met && density_met; }
};

/// A Morton-sorted copy of `body` with the SPH density (what sphrun's first step would see)
/// by `estimate` at h = eta (m/rho)^(1/3); the density loop's statistics in `stats` if given.
Particles with_sph_density(const Particles& body, double eta, scene::DensityEstimate estimate,
                           physics::DensityStats* stats = nullptr);

/// Mean SPH density per shell of `layout` against the profile. `p` must hold positions,
/// densities (SPH ones) and material IDs; radii are taken about the centre of mass.
/// With `spin`, a particle's radius is the volume-equivalent radius of its level spheroid.
ShellQuality shell_density_quality(const Particles& p, const Profile& profile,
                                   const BodyLayout& layout, double criterion, double kernel_gamma,
                                   const SpinProfile* spin = nullptr);

/// Settle `body` (as place_body made it) in place. Throws what run_scene throws (after removing
/// the temporary folder).
RelaxReport relax_body(Particles& body, const Profile& profile, const BodyLayout& layout,
                       const RelaxOptions& options);

/// One paragraph for standard error: the report with the criteria, met or not, and the
/// relaxed per-shell errors.
std::string format_relax_report(const RelaxReport& report, const RelaxOptions& options);

/// The scene a body is settled or checked with, typed (no TOML text): hydro (Wendland C2 with
/// `density_estimate`), artificial viscosity with Balsara's switch, tree self-gravity with
/// kernel softening, and with damping_timescale > 0 velocity damping with u held.
struct BodySceneSpec {
  std::string name;                      ///< for messages
  double t_end = 0, snapshot_every = 0;  ///< s
  double eta = 1.487, cfl = 0.2, av_alpha = 1.0, av_beta = 2.0, opening_angle = 0.5;
  scene::DensityEstimate density_estimate = scene::DensityEstimate::interface;
  double damping_timescale = 0;  ///< s; 0: no [damping]
  double angular_velocity = 0;   ///< rad/s: [damping] towards this solid-body rotation
};
scene::Scene body_scene(const BodySceneSpec& spec);

/// The numerical choices of `options` (RelaxOptions or StaticOptions: eta, cfl, av_alpha,
/// av_beta, opening_angle, density_estimate) in a spec named `name`.
template <class Options>
BodySceneSpec body_scene_spec(const Options& options, const std::string& name, double t_end,
                              double snapshot_every) {
  BodySceneSpec spec;
  spec.name = name;
  spec.t_end = t_end;
  spec.snapshot_every = snapshot_every;
  spec.eta = options.eta;
  spec.cfl = options.cfl;
  spec.av_alpha = options.av_alpha;
  spec.av_beta = options.av_beta;
  spec.opening_angle = options.opening_angle;
  spec.density_estimate = options.density_estimate;
  return spec;
}

/// Run `scene` on `body` (box 4 R of `profile`) in memory: `on_output` gets each snapshot (as
/// its file would hold it, t = 0 first). With a `work_dir` the run also writes its files
/// there. Returns the number of steps. Shared by relax_body and evolve_static.
long run_body_scene(scene::Scene scene, const Particles& body, const Profile& profile,
                    bool progress, const std::string& program, const std::string& work_dir,
                    const std::function<void(const io::Snapshot&)>& on_output);

}  // namespace sph::icgen
