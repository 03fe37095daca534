#pragma once
// Checkpoints: every allocated field (internal ones included) and the run state, the
// floating-point values as exact hex floats in /Parameters, so that `--resume` repeats the
// uninterrupted run bit for bit. The run state is one table (checkpoint.cpp) that both the
// writer and the reader walk, so the two cannot drift apart.
#include <string>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/integrator/diagnostics.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/parallel/communicator.hpp"

namespace sph::integrator {

/// What a run needs besides the particles to continue exactly where it stopped.
struct RunState {
  long step = 0;
  double time = 0;
  double next_snapshot_time = 0;
  int snapshot_index = 0;
  Conserved initial;  ///< conserved quantities at t = 0 (the drifts' reference)
  double gravity_time_step = 0;
  /// [run] time_bins: the output interval's timeline and its integer time (time_bins.hpp).
  double bins_t_begin = 0, bins_t_end = 0;
  long bins_now = 0;
};

using Parameters = std::vector<std::pair<std::string, std::string>>;

/// Writes `path` (atomically, as every snapshot): `header` at state.time, `parameters` plus the
/// run state, and every allocated field of `p` (moved out and back; unchanged on return).
/// Over ranks, `p` is this rank's share and the ranks write one file together.
void write_checkpoint(const std::string& path, const io::SnapshotHeader& header,
                      Parameters parameters, const RunState& state, Particles& p,
                      const parallel::Communicator& comm = parallel::Communicator{});

/// The run state recorded in a checkpoint's parameters; InputError naming `where` and the
/// missing key if one is absent.
RunState read_run_state(const Parameters& parameters, const std::string& where);

/// Writes a snapshot of `p` (moved out and back; unchanged on return, also on failure); over
/// ranks, of every rank's share, into one file (parallel::write_snapshot).
void write_particles(const std::string& path, io::Snapshot frame, Particles& p,
                     const std::vector<Field>& extra, const std::vector<Field>& excluded,
                     const parallel::Communicator& comm = parallel::Communicator{});

}  // namespace sph::integrator
