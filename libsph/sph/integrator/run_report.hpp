#pragma once
// What a run tells the user (PRODUCT.md, "What every run tells the user"): the progress line,
// the drift of momentum and angular momentum over the run, and the closing summary (steps,
// particle-updates per second, conservation, wall time by phase, what set the steps, and
// gravity's own split of its time).
#include <cmath>
#include <string>

#include "sph/core/phase_timer.hpp"
#include "sph/integrator/diagnostics.hpp"
#include "sph/integrator/simulation.hpp"

namespace sph::integrator {

/// The largest momentum and angular-momentum drift seen, relative to sum m|v| and to |L(0)|
/// (or, for a body that starts without spin, to the momentum scale times the extent).
class DriftTracker {
 public:
  /// `extent()` is called only when L(0) = 0.
  template <class Extent>
  void add(const Conserved& now, const Conserved& initial, Extent&& extent) {
    const double ps = std::max(initial.momentum_scale, now.momentum_scale);
    double dp = 0, dl = 0, l0 = 0;
    for (int c = 0; c < 3; ++c) {
      dp += std::pow(now.momentum[c] - initial.momentum[c], 2);
      dl += std::pow(now.angular_momentum[c] - initial.angular_momentum[c], 2);
      l0 += std::pow(initial.angular_momentum[c], 2);
    }
    if (ps > 0) momentum_ = std::max(momentum_, std::sqrt(dp) / ps);
    const double l_scale = std::sqrt(l0) > 0 ? std::sqrt(l0) : ps * extent();
    if (l_scale > 0) angular_ = std::max(angular_, std::sqrt(dl) / l_scale);
  }
  double momentum() const { return momentum_; }
  double angular_momentum() const { return angular_; }

 private:
  double momentum_ = 0, angular_ = 0;
};

/// Gravity's time over a run, split as the solver reports it (gravity::GravityResult).
struct GravityTotals {
  double seconds_tree = 0;    ///< moments and sink groups (the tree itself is the step's)
  double seconds_grad_h = 0;  ///< the zeta pass of the grad-h softening terms
  double seconds_walk = 0;    ///< walk and sums
  double particle_interactions = 0, multipole_interactions = 0;
  long calls = 0;
  /// The most tree nodes and particles one walk held (tree code; over MPI ranks the largest
  /// rank's locally essential tree, `over_ranks`).
  double nodes_held = 0, particles_held = 0;
  bool over_ranks = false;
};

/// One progress line on standard error; `updates`: the particle-updates of this run so far.
void print_progress(const std::string& program, double time, double t_start, double t_end,
                    double wall, long steps_this_run, long step, double updates);

/// The process's peak resident set size in bytes (getrusage; 0 where unavailable).
double peak_resident_bytes();

/// The closing summary on standard error.
void print_run_summary(const std::string& program, const RunSummary& s, const PhaseTimer& timer,
                       const GravityTotals* gravity);

}  // namespace sph::integrator
