#include "sph/integrator/run_report.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>

#include "sph/integrator/progress.hpp"

namespace sph::integrator {
namespace {

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

}  // namespace

double peak_resident_bytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  return 1024.0 * static_cast<double>(u.ru_maxrss);  // Linux: kilobytes
}

void print_progress(const std::string& program, double time, double t_start, double t_end,
                    double wall, long steps_this_run, long step, double updates) {
  const Progress e = estimate_progress(time, t_start, t_end, wall, steps_this_run);
  std::fprintf(stderr,
               "%s: %5.1f%%  t = %.4g s  step %ld  %.2f steps/s  %.3g updates/s  ETA %.0f s\n",
               program.c_str(), e.percent, time, step, e.steps_per_second,
               wall > 0 ? updates / wall : 0.0, e.eta_seconds);
}

void print_run_summary(const std::string& program, const RunSummary& s, const PhaseTimer& timer,
                       const GravityTotals* gravity) {
  std::fprintf(stderr,
               "%s: done: %ld steps to t = %.6g s in %.2f s wall, %.3g particle-updates/s\n",
               program.c_str(), s.steps, s.time, s.wall_seconds, s.updates_per_second);
  std::fprintf(stderr,
               "%s: conservation: energy %.3e, momentum %.3e, angular momentum %.3e (relative)\n",
               program.c_str(), s.energy_drift, s.momentum_drift, s.angular_momentum_drift);
  if (s.clamped_kicks > 0)
    std::fprintf(stderr,
                 "%s: warning: the floor of u (0 for an ideal gas or a table, -E0 eta^2/2 for "
                 "Tillotson) held %ld half kicks, adding %.3e of the energy scale (energy the "
                 "floor creates)\n",
                 program.c_str(), s.clamped_kicks, s.clamp_energy);
  if (s.omega_floored > 0 || s.interface_floored > 0)
    std::fprintf(stderr,
                 "%s: warning: the density's safeguards acted in %ld particle-steps (Omega outside "
                 "(0.2, inf) replaced by 1) and %ld (interface estimate, 1 - F held at 0.1): "
                 "there the force is not the exact gradient of the density, and energy is not "
                 "conserved exactly\n",
                 program.c_str(), s.omega_floored, s.interface_floored);
  if (s.particles > 0) {
    const double n = static_cast<double>(s.particles);
    std::fprintf(
        stderr,
        "%s: memory: particle fields %.0f B/particle%s, step's tree and structures "
        "%.0f B/particle, peak resident %.1f MB (%.0f B/particle)\n",
        program.c_str(), s.field_bytes_per_particle,
        s.pool_bytes > 0 ? (" + pools " + fmt("%.1f", s.pool_bytes / 1e6) + " MB").c_str() : "",
        s.structure_bytes / n, s.peak_resident_bytes / 1e6, s.peak_resident_bytes / n);
  }
  std::string phases;
  double total = 0;
  for (double x : timer.total()) total += x;
  for (std::size_t k = 0; k < phase_count; ++k)
    if (timer.total()[k] > 0)
      phases += " " + std::string(phase_names[k]) + " " + fmt("%.2f", timer.total()[k]) + "s (" +
                fmt("%.0f", 100 * timer.total()[k] / std::max(total, 1e-300)) + "%)";
  std::fprintf(stderr, "%s: wall time by phase:%s\n", program.c_str(), phases.c_str());
  if (gravity && gravity->calls > 0) {
    const double per_call = 1.0 / static_cast<double>(gravity->calls);
    std::fprintf(stderr,
                 "%s: gravity: moments and groups %.2fs, grad-h terms %.2fs, walk %.2fs; per "
                 "step %.3g particle and %.3g multipole interactions\n",
                 program.c_str(), gravity->seconds_tree, gravity->seconds_grad_h,
                 gravity->seconds_walk, gravity->particle_interactions * per_call,
                 gravity->multipole_interactions * per_call);
    if (gravity->nodes_held > 0)
      std::fprintf(stderr, "%s: gravity tree: a walk held up to %.0f nodes and %.0f particles%s\n",
                   program.c_str(), gravity->nodes_held, gravity->particles_held,
                   gravity->over_ranks ? " on one rank (its locally essential tree)" : "");
  }
  if (!s.particles_per_bin.empty()) {
    std::string bins;
    for (std::size_t b = 0; b < s.particles_per_bin.size(); ++b)
      if (s.particles_per_bin[b] > 0)
        bins += " " + std::to_string(b) + " (" + fmt("%.3g", s.bin_seconds[b]) +
                " s): " + std::to_string(s.particles_per_bin[b]);
    std::fprintf(stderr, "%s: particles per time bin at the end:%s\n", program.c_str(),
                 bins.c_str());
    std::fprintf(stderr,
                 "%s: time bins: %.4g particle-updates, %.1f%% fewer than %.4g for one global "
                 "step over the same steps\n",
                 program.c_str(), s.particle_updates,
                 s.particle_updates_global > 0
                     ? 100 * (1 - s.particle_updates / s.particle_updates_global)
                     : 0.0,
                 s.particle_updates_global);
  }
  std::string limits;
  for (std::size_t k = 0; k < step_limit_count; ++k)
    if (s.steps_limited_by[k] > 0)
      limits +=
          " " + std::string(step_limit_names[k]) + " " + std::to_string(s.steps_limited_by[k]);
  if (!limits.empty())
    std::fprintf(stderr, "%s: steps set by:%s\n", program.c_str(), limits.c_str());
}

}  // namespace sph::integrator
