#pragma once
// A scene (TOML, PRODUCT.md "Scenes") parsed once into typed configuration. A section per
// effect; an absent section is an absent effect (std::nullopt): its code does not run and its
// fields are never allocated. The hot code reads these structs, never strings. Each section's
// keys, defaults and checks are declared once, by its declare_keys (here for [run] and [box],
// in physics/<effect>/config.hpp for the effects), which the reader and the schema walk.
#include <array>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sph/eos/materials.hpp"
#include "sph/physics/damping/config.hpp"
#include "sph/physics/fracture/config.hpp"
#include "sph/physics/gravity/config.hpp"
#include "sph/physics/hydro/config.hpp"
#include "sph/physics/strength/config.hpp"
#include "sph/physics/viscosity/config.hpp"

namespace sph::scene {

struct RunConfig {
  std::string ic;    ///< initial conditions, resolved from the scene's folder; "-" = stdin
  double t_end = 0;  ///< simulated end time, s
  std::string output_dir = "out";
  double snapshot_every = 0;      ///< simulated time between snapshots; 0: start and end only
  double checkpoint_every = 600;  ///< wall-clock seconds between checkpoints; 0: none
  int dimension = 3;              ///< 1, 2 or 3 (1D/2D for verification problems)
  double dt_max = std::numeric_limits<double>::infinity();
  double dt_min = 0;   ///< floor: a step below it stops the run (0: 1e-12 t_end)
  long max_steps = 0;  ///< 0: unlimited
  /// Track each particle's highest pressure (PeakPressures in snapshots and checkpoints):
  /// after every EOS update P_peak = max(P_peak, P), starting from the IC's PeakPressures if
  /// it has them, else from the first pressure. Needs [hydro]. Off: the field is not allocated.
  bool track_peak_pressure = false;
  /// Individual time steps: each particle on its own power-of-two step (integrator/
  /// time_bins.hpp). Off: one global step.
  bool time_bins = false;
  /// With time_bins: the limiter (no step above 4 times a neighbour's; waking). Off only to
  /// show what it prevents (a blast that runs through cold gas unseen).
  bool time_step_limiter = true;
};

template <class Keys>
void declare_keys(Keys& k, RunConfig& c) {
  k.path("ic", c.ic);
  k.required_positive("t_end", c.t_end, "");
  k.path("output_dir", c.output_dir);
  k.number("snapshot_every", c.snapshot_every);
  k.number("checkpoint_every", c.checkpoint_every);
  k.integer("dimension", c.dimension, 1, 3, "1, 2 or 3");
  k.positive("dt_max", c.dt_max);
  k.number("dt_min", c.dt_min);
  k.integer("max_steps", c.max_steps, 0, std::numeric_limits<long>::max(), "at least 0");
  k.boolean("track_peak_pressure", c.track_peak_pressure);
  k.boolean("time_bins", c.time_bins);
  k.boolean("time_step_limiter", c.time_step_limiter);
}

struct BoxConfig {
  std::array<double, 3> periodic{0, 0, 0};  ///< box size per axis, m; 0: open along that axis
};

template <class Keys>
void declare_keys(Keys& k, BoxConfig& c) {
  k.lengths("periodic", c.periodic);
}

// The effects' configurations are declared by the effects (physics/<effect>/config.hpp); the
// scene holds them under these names.
using DensityEstimate = physics::DensityEstimate;
using physics::density_estimate_name;
using physics::parse_density_estimate;
using HydroConfig = physics::HydroConfig;
using ArtificialViscosityConfig = physics::ArtificialViscosityConfig;
using ArtificialConductivityConfig = physics::ArtificialConductivityConfig;
using GravityConfig = physics::GravityConfig;
using DampingConfig = physics::DampingConfig;
using StrengthConfig = physics::StrengthConfig;
using FractureConfig = physics::FractureConfig;

struct Scene {
  std::string path;       ///< the scene file (for messages)
  std::string directory;  ///< its folder: relative paths are resolved from here
  RunConfig run;
  std::optional<BoxConfig> box;
  std::optional<HydroConfig> hydro;
  std::optional<ArtificialViscosityConfig> artificial_viscosity;
  std::optional<ArtificialConductivityConfig> artificial_conductivity;
  std::optional<GravityConfig> self_gravity;
  std::optional<DampingConfig> damping;
  std::optional<StrengthConfig> strength;
  std::optional<FractureConfig> fracture;
  /// [materials.ID] tables, typed as the EOS registry takes them (numbers or strings).
  std::map<int, eos::MaterialKeys> materials;
  /// Every entry as "section:key" -> value, for the record in snapshots.
  std::vector<std::pair<std::string, std::string>> parameters;

  /// Effects switched on, in step order (for the start-up message).
  std::vector<std::string> effects() const;
};

/// Parse a scene file with `--set section.key=value` overrides applied first. Errors name
/// the file, the section and key, and list the known ones.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
/// Same from text (`name` is used in messages; relative paths resolve from `directory`).
Scene parse_scene(const std::string& text, const std::string& name, const std::string& directory,
                  const std::vector<std::string>& overrides = {});

/// A run's recorded entries (a snapshot's or checkpoint's /Parameters) as `--set` overrides
/// "section.key=value", so that a resumed run continues the settings it ran with (issue 25,
/// item 6). Entries that are not scene keys (run:scene_file, run:effects, checkpoint:*) and
/// those a resume does not take (run:ic, run:output_dir) are left out.
std::vector<std::string> recorded_overrides(
    const std::vector<std::pair<std::string, std::string>>& parameters);

}  // namespace sph::scene
