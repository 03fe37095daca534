#pragma once
// `analyze conservation RUNDIR`: the drift of the conserved quantities over a run and its cost,
// from sphrun's diagnostics table (PRODUCT.md: `step time dt E_kin E_int E_pot E_tot p_x p_y
// p_z L_x L_y L_z wall_s updates_per_s`, then per-phase wall times `t_<phase>`; wall_s is the
// wall time since the start, updates_per_s that of the step). Drifts are the largest
// deviation from the first row over the run, and the deviation at the end:
//   energy:   |E_tot(t) - E_tot(0)| / max_t max(|E_kin|, |E_int|, |E_pot|)  (the sum can be
//             near zero for a bound body, so it is judged against its largest term);
//   momentum: |p(t) - p(0)|, and relative to sum m|v| when the table has a `p_scale` column;
//   angular:  |L(t) - L(0)|, and relative to max_t |L(t)| when that is non-zero.
// Mean updates per second are weighted by each step's wall time.
#include <string>
#include <utility>
#include <vector>

namespace sph::analysis {

struct ConservationReport {
  std::vector<std::pair<std::string, double>> values;  ///< in print order
  double get(const std::string& key) const;
};

/// `path` is a run folder (its diagnostics.tsv is read) or the table itself.
ConservationReport conservation_report(const std::string& path);

/// The drifts row by row, for plots: energy (E_tot(t) - E_tot(0)) / E_scale (signed, the
/// report's scale); momentum |p(t) - p(0)| relative to sum m|v| when the table has p_scale
/// (else in kg m/s); angular momentum |L(t) - L(0)| relative to max |L| (else absolute); dt.
struct ConservationHistory {
  std::vector<double> time, dt, energy, momentum, angular_momentum;
  bool momentum_relative = false, angular_relative = false;
};
ConservationHistory conservation_history(const std::string& path);

std::string format_report_tsv(const ConservationReport& report);
std::string format_report_json(const ConservationReport& report);

}  // namespace sph::analysis
