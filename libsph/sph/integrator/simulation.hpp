#pragma once
// A run of a scene: the step recipe in one place (docs/ARCHITECTURE.md, "Step recipe").
//
//   kick half:  v_half = v + a dt/2,  u_half = u + du/dt dt/2
//   drift:      x += v_half dt;  predict v = v_half + a dt/2, u = u_half + du/dt dt/2
//   derivatives at the new positions (each effect only if the scene names it):
//               sort (Morton) -> tree + density/h -> EOS -> hydro forces -> gravity -> damping
//   kick half:  v = v_half + a_new dt/2,  u = u_half + du/dt_new dt/2
//
// Kick-drift-kick leapfrog (Springel 2005, GADGET-2, sec. 3; Price 2012, sec. 6) with one
// global step from the CFL, acceleration, energy-change and gravity criteria. The step is
// global now; the criteria are per particle so that power-of-two time-step bins can follow.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "sph/integrator/time_step.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"

namespace sph::integrator {

struct RunOptions {
  bool progress = true;    ///< progress lines on standard error
  std::string resume_dir;  ///< resume from resume_dir/checkpoint.h5
  std::string program = "sphrun";
  /// Called with each snapshot as its file holds it (the written fields), at every output
  /// time: a run in memory reads its results here (icgen body --relax, tests). Over MPI
  /// ranks it is called on rank 0 only, with every rank's particles.
  std::function<void(const io::Snapshot&)> on_output;
  /// false: in memory, no file at all (no folder, snapshots, diagnostics.tsv, checkpoints).
  bool write_files = true;
  /// A new run into a folder that holds another run's files removes them first (sphrun
  /// --overwrite); without it such a folder is refused (io/run_folder.hpp).
  bool overwrite = false;
  /// Run even when the outputs are estimated beyond the sane bound (sphrun --force):
  /// more than 10 000 snapshots (issue 25, item 8).
  bool force = false;
  /// Over MPI ranks: the initial state given to run_scene is this rank's share of the file's
  /// rows (io::ReadOptions::share_index), not the whole of it.
  bool initial_is_share = false;
};

struct RunSummary {
  long steps = 0;
  double time = 0;
  double wall_seconds = 0;
  double updates_per_second = 0;  ///< particle-updates per second over the run
  double energy_drift = 0;        ///< |E_tot - E_tot(0)| / (|E_kin| + |E_int| + |E_pot|)(0)
  double momentum_drift = 0;      ///< |p - p(0)| / sum m|v| (max over the run)
  double angular_momentum_drift = 0;
  /// The floor of u in the kicks (Leapfrog::ClampRecord): half kicks it raised, and the
  /// energy it added relative to the energy scale of energy_drift.
  long clamped_kicks = 0;
  double clamp_energy = 0;
  /// The density stage's safeguards (StepRecipe::DensityFloors), in particle-steps of this
  /// process: Omega replaced by 1, the interface estimate's 1 - F floored at 0.1.
  long omega_floored = 0;
  long interface_floored = 0;
  int snapshots_written = 0;
  /// This process's steps by what set them (index: integrator::StepLimit; global step only).
  std::array<long, step_limit_count> steps_limited_by{};
  /// [run] time_bins: particles per bin at the end (index: bin, a step of 2^bin ticks of
  /// the last output interval, bin_seconds[bin] s), and the particle-updates of this process
  /// against the N per step that one global step would have made.
  std::vector<long> particles_per_bin;
  std::vector<double> bin_seconds;
  double particle_updates = 0;
  double particle_updates_global = 0;
  /// Memory: the particle fields per particle, the pools (flaws) in all, the step's tree and
  /// other structures kept between steps, and the process's peak resident size (getrusage).
  std::size_t particles = 0;
  double field_bytes_per_particle = 0;
  double pool_bytes = 0;
  double structure_bytes = 0;
  double peak_resident_bytes = 0;
};

/// Run `scene` from `initial` (already read; validated). Writes snapshots, diagnostics.tsv
/// and checkpoints to scene.run.output_dir. Throws NumericalError after writing a last
/// snapshot if the state goes bad.
RunSummary run_scene(const scene::Scene& scene, io::Snapshot initial, const RunOptions& options);

/// Resume: read output_dir/checkpoint.h5 and continue to scene.run.t_end.
RunSummary resume_scene(const scene::Scene& scene, const RunOptions& options);

}  // namespace sph::integrator
