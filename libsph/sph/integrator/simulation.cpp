#include "sph/integrator/simulation.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/core/phase_timer.hpp"
#include "sph/core/sfc.hpp"
#include "sph/integrator/checkpoint.hpp"
#include "sph/integrator/diagnostics.hpp"
#include "sph/integrator/leapfrog.hpp"
#include "sph/integrator/run_report.hpp"
#include "sph/integrator/step_recipe.hpp"
#include "sph/integrator/time_bins.hpp"
#include "sph/integrator/time_step.hpp"
#include "sph/io/disk_space.hpp"
#include "sph/io/run_folder.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/parallel/agreement.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/parallel/domain.hpp"
#include "sph/parallel/migration.hpp"
#include "sph/physics/hydro/prediction.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::integrator {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

// `target` less a relative tolerance towards minus infinity, whatever its sign (an IC may start
// at a negative time: target (1 - rel) would then lie after it; issue 25, item 12).
double just_below(double target, double rel) {
  return target >= 0 ? target * (1 - rel) : target * (1 + rel);
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

class Simulation {
 public:
  Simulation(const scene::Scene& scene, io::Snapshot state, const RunOptions& options)
      : scene_(scene),
        options_(options),
        p_(std::move(state.particles)),
        time_(state.header.time),
        recipe_(scene, p_, options.initial_is_share ? comm_ : parallel::Communicator{}),
        leapfrog_(recipe_.evolved(), recipe_.boundary(), &recipe_.materials()) {
    if (comm_.distributed())
      start_distributed();
    else
      recipe_.finish_start(p_, comm_);
    header_ = state.header;
    header_.periodic = recipe_.boundary().any_periodic();
    if (scene_.box)
      for (int c = 0; c < 3; ++c) header_.box_size[c] = scene_.box->periodic[c];
    header_.dimension = scene_.run.dimension;
    drop_stale_peak_pressure();
    if (progress() && !recipe_.dropped_fields().empty()) {
      std::string names;
      for (Field f : recipe_.dropped_fields())
        names += (names.empty() ? "" : ", ") + std::string(info(f).swift_name);
      std::fprintf(stderr,
                   "%s: note: the initial conditions' %s are dropped (no effect of this scene "
                   "updates them)\n",
                   options_.program.c_str(), names.c_str());
    }
  }

  void restore_run_state(const Parameters& params) {
    const RunState r = read_run_state(params, scene_.run.output_dir + "/checkpoint.h5");
    step_ = r.step;
    time_ = r.time;
    next_snapshot_time_ = r.next_snapshot_time;
    // A finished run's checkpoint has no next output (infinity). Extended to a later t_end it
    // goes on along its snapshot grid from its end, which was an output (issue 25, item 6).
    if (!std::isfinite(next_snapshot_time_) && time_ < scene_.run.t_end) {
      const double every = scene_.run.snapshot_every;
      next_snapshot_time_ =
          every > 0 ? std::min(time_ + every, scene_.run.t_end) : scene_.run.t_end;
    }
    snapshot_index_ = r.snapshot_index;
    initial_ = r.initial;
    recipe_.restore_gravity_time_step(r.gravity_time_step);
    if (binned()) {
      if (!p_.has(Field::step_begin) || !p_.has(Field::step_end))
        throw InputError(scene_.run.output_dir + "/checkpoint.h5",
                         "[run] time_bins is on but the checkpoint has no time bins (it was "
                         "written by a run with one global step)");
      bins_.restore(r.bins_t_begin, r.bins_t_end, r.bins_now);
    } else if (p_.has(Field::step_begin)) {
      // Mid-interval, inactive particles hold predicted values and half-step copies of
      // their own steps: one global step cannot continue from them.
      throw InputError(scene_.run.output_dir + "/checkpoint.h5",
                       "the checkpoint was written with [run] time_bins on: resume with it on");
    }
    resumed_ = true;
  }

  RunSummary run() {
    const auto start = clock_type::now();
    // In memory (RunOptions::write_files off) a run writes no file: no folder, no table.
    const bool files = !in_memory();
    // The folder is this run's alone: locked while it writes, and a new run neither mixes with
    // nor silently replaces another run's files (issue 25, item 3).
    // Over ranks, rank 0 writes every file; what it meets there is every rank's error.
    std::optional<io::RunFolderLock> lock;
    std::optional<DiagnosticsTable> table;
    const std::size_t total = particles();
    parallel::agreed(comm_, [&] {
      if (!files || !comm_.root()) return;
      fs::create_directories(scene_.run.output_dir);
      lock.emplace(scene_.run.output_dir);
      if (!resumed_) io::prepare_new_run_folder(scene_.run.output_dir, options_.overwrite);
      check_output_volume(total);
      table.emplace(scene_.run.output_dir + "/diagnostics.tsv", resumed_ ? step_ : -1);
    });
    const double t_end = scene_.run.t_end;
    if (!resumed_) {
      if (binned()) {
        // All particles active at integer time 0 of the first output interval.
        bins_.start_interval(p_, time_, first_interval_end());
        derivatives(IntegerTime{0});
      } else {
        derivatives();
      }
      check_state("initial state");
      if (options_.progress) warn_about_scales();
      initial_ = measure(p_, {}, comm_);
      next_snapshot_time_ = time_;
      {
        auto io = timer_.time(Phase::io);
        write_due_snapshot();
      }
      if (binned()) open_steps();
      if (table) table->write(step_, time_, 0.0, initial_, 0.0, 0.0, timer_.step(), total);
    }
    auto last_checkpoint = clock_type::now();
    auto last_progress = clock_type::now();
    long steps_this_run = 0;
    double updates = 0;
    const double t_this_run = time_;  // where this process started (later than 0 on --resume)
    while (time_ < t_end * (1 - 1e-14)) {
      if (scene_.run.max_steps > 0 && step_ >= scene_.run.max_steps) break;
      timer_.new_step();
      const auto step_start = clock_type::now();
      const auto [dt, active] = binned() ? binned_step() : global_step();
      ++step_;
      ++steps_this_run;
      check_state("step");
      updates += static_cast<double>(active);
      updates_global_ += static_cast<double>(p_.size());
      {
        auto io = timer_.time(Phase::io);
        write_due_snapshot();
      }
      if (binned() && time_ < t_end * (1 - 1e-14)) open_steps();
      const double step_wall =
          std::chrono::duration<double>(clock_type::now() - step_start).count();
      const Conserved now = measure(p_, {}, comm_);
      track_drift(now);
      const std::size_t updated =
          comm_.distributed()
              ? static_cast<std::size_t>(comm_.sum(static_cast<std::int64_t>(active)))
              : active;
      const double wall = std::chrono::duration<double>(clock_type::now() - start).count();
      if (table)
        table->write(step_, time_, dt, now, wall,
                     step_wall > 0 ? static_cast<double>(updated) / step_wall : 0.0, timer_.step(),
                     updated);
      // Rank 0's clock decides for all ranks.
      if (files && scene_.run.checkpoint_every > 0 &&
          comm_.any(comm_.root() &&
                    std::chrono::duration<double>(clock_type::now() - last_checkpoint).count() >=
                        scene_.run.checkpoint_every)) {
        if (table) table->flush();
        write_checkpoint();
        last_checkpoint = clock_type::now();
      }
      if (progress() &&
          std::chrono::duration<double>(clock_type::now() - last_progress).count() >= 5.0) {
        print_progress(options_.program, time_, t_this_run, scene_.run.t_end, wall, steps_this_run,
                       step_, updates);
        last_progress = clock_type::now();
      }
    }
    if (table) table->flush();
    if (files && scene_.run.checkpoint_every > 0) write_checkpoint();
    RunSummary s;
    s.steps = step_;
    s.time = time_;
    s.wall_seconds = std::chrono::duration<double>(clock_type::now() - start).count();
    s.updates_per_second = s.wall_seconds > 0 ? updates / s.wall_seconds : 0;
    const Conserved end = measure(p_, {}, comm_);
    track_drift(end);
    const double e_scale =
        std::abs(initial_.kinetic) + std::abs(initial_.internal) + std::abs(initial_.potential);
    s.energy_drift = e_scale > 0 ? std::abs(end.total() - initial_.total()) / e_scale : 0;
    s.clamped_kicks = leapfrog_.clamped().kicks;
    s.clamp_energy = e_scale > 0 ? leapfrog_.clamped().energy / e_scale : 0;
    s.omega_floored = recipe_.density_floors().omega;
    s.interface_floored = recipe_.density_floors().interface;
    s.momentum_drift = drift_.momentum();
    s.angular_momentum_drift = drift_.angular_momentum();
    s.snapshots_written = snapshots_written_;
    s.steps_limited_by = steps_limited_by_;
    if (comm_.distributed()) {
      updates = static_cast<double>(comm_.sum(static_cast<std::int64_t>(updates)));
      s.updates_per_second = s.wall_seconds > 0 ? updates / s.wall_seconds : 0;
      s.omega_floored = comm_.sum(s.omega_floored);
      s.interface_floored = comm_.sum(s.interface_floored);
    }
    s.particle_updates = updates;
    s.particle_updates_global = updates_global_;
    s.particles = particles();
    s.field_bytes_per_particle = static_cast<double>(p_.bytes_per_particle());
    s.pool_bytes = static_cast<double>(p_.pool_bytes());
    s.structure_bytes = static_cast<double>(recipe_.structure_bytes());
    s.peak_resident_bytes = peak_resident_bytes();
    if (binned()) {
      auto h = bins_.histogram(p_);
      if (comm_.distributed()) {
        std::array<std::int64_t, max_bin + 1> all{};
        std::copy(h.begin(), h.end(), all.begin());
        comm_.sum(all);
        std::copy(all.begin(), all.end(), h.begin());
      }
      s.particles_per_bin.assign(h.begin(), h.end());
      for (int b = 0; b <= max_bin; ++b)
        s.bin_seconds.push_back(bins_.timeline().step(static_cast<TimeBin>(b)));
    }
    GravityTotals gravity = recipe_.gravity_totals();
    if (comm_.distributed()) {
      std::array<double, 2> held{gravity.nodes_held, gravity.particles_held};
      comm_.max(held);
      gravity.nodes_held = held[0];
      gravity.particles_held = held[1];
      gravity.over_ranks = true;
    }
    if (progress())
      print_run_summary(options_.program, s, timer_, scene_.self_gravity ? &gravity : nullptr);
    return s;
  }

 private:
  // ---- set-up ------------------------------------------------------------------------
  void drop_stale_peak_pressure() {
    // Peak pressure ([run] track_peak_pressure) is allocated by the first EOS update, or kept
    // from the IC. Off, an IC's PeakPressures would go stale (they would miss this run's
    // pressures), so they are dropped rather than written again under the same name.
    if (!scene_.run.track_peak_pressure && p_.has(Field::peak_pressure)) {
      p_.release(Field::peak_pressure);
      if (options_.progress)
        std::fprintf(stderr,
                     "%s: note: the initial conditions' PeakPressures are dropped ([run] "
                     "track_peak_pressure is off)\n",
                     options_.program.c_str());
    }
  }

  // ---- the step recipe (step_recipe.hpp) ----------------------------------------------
  void derivatives(std::optional<IntegerTime> active_at = std::nullopt,
                   const StepLengths& lengths = {}) {
    try {
      recipe_.derivatives(p_, step_, time_, timer_, active_at, lengths);
    } catch (const NumericalError& e) {
      fail(e.what());
    }
  }

  // ---- one step --------------------------------------------------------------------------
  struct StepTaken {
    double dt;
    std::size_t active;
  };

  // One global step: kick-drift-kick with the smallest step of all particles' criteria.
  StepTaken global_step() {
    const double t_end = scene_.run.t_end;
    auto [dt, limit] = time_step();
    // Land exactly on snapshot times and the end time.
    const double to_output = std::min(t_end - time_, next_snapshot_time_ - time_);
    if (to_output < dt) dt = to_output, limit = StepLimit::output;
    if (!(dt >= dt_floor()) && time_ + dt < t_end * (1 - 1e-14) &&
        time_ + dt < just_below(next_snapshot_time_, 1e-14))
      stop_if(collapse_message(dt, dt_floor(), limiting_particle()));
    kick_drift(dt);
    derivatives(std::nullopt, StepLengths{dt, nullptr});
    final_kick(dt);
    time_ += dt;
    ++steps_limited_by_[static_cast<std::size_t>(limit)];
    return {dt, p_.size()};
  }

  // ---- individual time steps (time_bins.hpp) ----------------------------------------------
  bool binned() const { return scene_.run.time_bins; }

  // Outputs are full synchronisations: each interval of the timeline ends at the next one.
  double first_interval_end() const {
    const double every = scene_.run.snapshot_every;
    return every > 0 ? std::min(time_ + every, scene_.run.t_end) : scene_.run.t_end;
  }

  // To the next end of any particle's step: drift all, predict the inactive ones, new rates
  // for the active ones and their closing kicks.
  StepTaken binned_step() {
    IntegerTime ti = bins_.next_end(p_);
    if (comm_.distributed()) ti = comm_.min(ti);
    const double t_new = bins_.timeline().time(ti);
    const double dt = t_new - time_;
    {
      auto t = timer_.time(Phase::integrate);
      leapfrog_.drift(p_, dt);
      bins_.advance(ti);
      time_ = t_new;
      // The continuity density is a kicked value: the leapfrog predicts it with the others,
      // and h follows it; a summed density is drifted by the continuity equation.
      const bool continuity =
          scene_.hydro && scene_.hydro->density_estimate == physics::DensityEstimate::continuity;
      if (scene_.hydro) {
        bins_.inactive(p_, mask_);
        if (!continuity) physics::predict_density_and_h(p_, dt, scene_.run.dimension, mask_);
      }
      bins_.prediction_offsets(p_, offsets_);
      bins_.half_steps(p_, halves_);
      leapfrog_.predict(p_, offsets_, halves_);
      if (continuity)
        physics::smoothing_length_from_density(p_, scene_.hydro->eta, scene_.run.dimension,
                                               scene_.hydro->h_min, scene_.hydro->h_max, mask_);
      recipe_.constrain(p_);
    }
    derivatives(ti, StepLengths{0, &bins_.timeline()});
    auto t = timer_.time(Phase::integrate);
    // Over ranks the recipe has dropped its halos: the active set of the particles kept.
    if (comm_.distributed()) bins_.active(p_, closing_);
    const std::span<const std::uint8_t> active =
        comm_.distributed() ? std::span<const std::uint8_t>(closing_) : recipe_.active_mask();
    bins_.half_steps(p_, offsets_);
    leapfrog_.kick(p_, Leapfrog::Kick::closing, offsets_, active);
    recipe_.constrain(p_, active, /*closing=*/true);
    std::size_t count = 0;
    for (const std::uint8_t a : active) count += a;
    return {dt, count};
  }

  // New steps for the particles whose step ended now (all of them at an output, where the
  // next interval begins), and their opening kicks; the limiter's wake-ups.
  void open_steps() {
    if (bins_.now() == max_ticks) bins_.start_interval(p_, time_, interval_end());
    auto t = timer_.time(Phase::integrate);
    bins_.active(p_, mask_);
    wanted_.assign(p_.size(), std::numeric_limits<double>::infinity());
    recipe_.particle_time_steps(p_, wanted_);
    std::size_t shortest = p_.size();
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (mask_[i] && (shortest == p_.size() || !(wanted_[i] >= wanted_[shortest]))) shortest = i;
    stop_if(shortest < p_.size() && !(wanted_[shortest] >= dt_floor())
                ? collapse_message(wanted_[shortest], dt_floor(), shortest)
                : std::string());
    TimeBins::Limiter limiter;
    if (scene_.hydro && scene_.run.time_step_limiter) {
      limiter.search = &recipe_.search();
      limiter.courant =
          2 * scene_.hydro->cfl * kernels::kernel_gamma(scene_.hydro->kernel, scene_.run.dimension);
    }
    const TimeBins::NewSteps steps =
        comm_.distributed() && limiter.search != nullptr
            ? limited_steps_over_ranks(limiter.courant)
            : bins_.begin_steps(p_, mask_, wanted_, limiter, opening_, correction_, woken_);
    stop_if(steps.collapsed != TimeBins::NewSteps{}.collapsed
                ? collapse_message(wanted_[steps.collapsed], bins_.timeline().time_base(),
                                   steps.collapsed)
                : std::string());
    leapfrog_.kick(p_, Leapfrog::Kick::opening, opening_, mask_);
    recipe_.constrain(p_, mask_);
    if (steps.woken > 0) {
      leapfrog_.kick(p_, Leapfrog::Kick::correction, correction_, woken_);
      recipe_.constrain(p_, woken_);
    }
  }

  // The limiter over ranks: an active particle's bin is limited by its neighbours', some of
  // them another rank's, and it wakes neighbours that may be another rank's. So the halos
  // are brought back (positions have not moved since the decomposition), with the owners'
  // wanted steps; every rank decides for its particles and the halos (TimeBins::limit_steps,
  // the same decisions as the serial run's: they depend on the neighbours' bins alone), the
  // halos' wake-ups go to their owners (the smallest: an exact minimum), and each rank sets
  // its own particles' steps.
  TimeBins::NewSteps limited_steps_over_ranks(double courant) {
    const double gamma = kernels::kernel_gamma(scene_.hydro->kernel, scene_.run.dimension);
    domain_->exchange_halos(p_, recipe_.support_radii(p_));
    const std::vector<std::uint8_t> owned(domain_->owned().begin(), domain_->owned().end());
    std::vector<double> wanted(p_.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0, k = 0; i < p_.size(); ++i)
      if (owned[i]) wanted[i] = wanted_[k++];
    domain_->refresh_values(wanted);
    std::vector<std::uint8_t> active;
    bins_.active(p_, active);
    tree::NeighbourSearch search(recipe_.boundary());
    search.build(std::as_const(p_).vec(Field::position),
                 std::as_const(p_).real(Field::smoothing_length), gamma);
    TimeBins::Limiter limiter;
    limiter.search = &search;
    limiter.courant = courant;
    TimeBins::NewSteps steps = bins_.limit_steps(p_, active, wanted, limiter);
    domain_->reduce_min_to_owners(bins_.wakes());
    // The first collapsed particle, if it is this rank's (a halo's owner reports its own).
    std::size_t collapsed = TimeBins::NewSteps{}.collapsed;
    if (steps.collapsed < p_.size() && owned[steps.collapsed])
      collapsed = static_cast<std::size_t>(
          std::count(owned.begin(), owned.begin() + static_cast<std::ptrdiff_t>(steps.collapsed),
                     std::uint8_t{1}));
    bins_.keep_scratch(owned);
    domain_->drop_halos(p_);
    steps.collapsed = collapsed;
    steps.woken = bins_.apply_steps(p_, mask_, opening_, correction_, woken_);
    return steps;
  }

  // The next output after time_ (write_due_snapshot has moved next_snapshot_time_ on).
  double interval_end() const { return std::min(next_snapshot_time_, scene_.run.t_end); }

  double dt_floor() const {
    return scene_.run.dt_min > 0 ? scene_.run.dt_min : 1e-12 * scene_.run.t_end;
  }

  std::pair<double, StepLimit> time_step() const {
    return recipe_.time_step(
        p_, scene_.run.snapshot_every > 0 ? scene_.run.snapshot_every : scene_.run.t_end - time_);
  }

  void kick_drift(double dt) {
    auto t = timer_.time(Phase::integrate);
    leapfrog_.kick_drift(p_, dt);
    recipe_.constrain(p_);
  }

  void final_kick(double dt) {
    auto t = timer_.time(Phase::integrate);
    leapfrog_.final_kick(p_, dt);
    recipe_.constrain(p_, {}, /*closing=*/true);
  }

  // PRODUCT.md: warn where the scene's scales say an omitted effect matters or an included
  // one does not. The measure is the ratio of the gravitational to the pressure/sound-speed
  // scale, G M / (R c^2), with c the mass-weighted mean sound speed: above 1e-2 gravity
  // shapes the flow within a sound-crossing time; below 1e-6 it is negligible there.
  /// The outputs this run will write, estimated before it starts (issue 25, item 8): beyond
  /// the disk's free space it cannot finish; beyond 10 000 snapshots it is almost surely a
  /// mistyped snapshot_every (1e-9 wrote 12 256 files in a minute): refused unless forced.
  void check_output_volume(std::size_t total_particles) const {
    const double every = scene_.run.snapshot_every, span = scene_.run.t_end - time_;
    const double count = every > 0 ? std::floor(span / every) + 2 : 2;
    // This rank's share scaled to all particles (a snapshot holds every rank's).
    const auto bytes = static_cast<double>(io::estimated_file_bytes(p_)) *
                       static_cast<double>(total_particles) /
                       static_cast<double>(std::max<std::size_t>(1, p_.size()));
    const double total = count * bytes;
    char what[200];
    std::snprintf(what, sizeof what, "about %.0f snapshots of %.3g MB (%.3g GB)", count,
                  bytes / 1e6, total / 1e9);
    if (count > 10000 && !options_.force)
      throw InputError(scene_.run.output_dir,
                       std::string("this run would write ") + what +
                           ": [run] snapshot_every = " + format_number(every, 6) + " s over " +
                           format_number(span, 6) + " s; raise snapshot_every, or give --force");
    io::require_space(scene_.run.output_dir, static_cast<std::uint64_t>(std::min(total, 1e18)),
                      scene_.run.output_dir, std::string("the run's ") + what);
  }

  void warn_about_scales() const {
    if (!scene_.hydro) return;  // (collective: a rank without particles takes part too)
    // Above 1 the step is longer than a signal's crossing of the kernel (issue 25, item 9):
    // explicit SPH is then unstable; 0.1-0.3 is the usual range.
    if (scene_.hydro->cfl > 1)
      std::fprintf(stderr,
                   "%s: warning: [hydro] cfl = %g is above 1: a step is then longer than a "
                   "signal takes to cross the kernel and the run is unstable (usual: 0.1-0.3)\n",
                   options_.program.c_str(), scene_.hydro->cfl);
    const auto m = p_.real(Field::mass);
    const auto c = p_.real(Field::sound_speed);
    parallel::ExactSum mass_sum, c2_sum;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      mass_sum.add(m[i]);
      c2_sum.add(m[i] * c[i] * c[i]);
    }
    comm_.sum(mass_sum);
    comm_.sum(c2_sum);
    const double mass = mass_sum.value();
    const double c2 = c2_sum.value() / mass;
    const double radius = 0.5 * extent();
    if (!(c2 > 0) || !(radius > 0)) return;
    const double G = scene_.self_gravity ? scene_.self_gravity->solver.G : constants::G;
    const double ratio = G * mass / (radius * c2);
    std::ostringstream m_text;
    m_text.precision(3);
    m_text << "G M / (R c^2) = " << ratio << " (M = " << mass << " kg, R = " << radius
           << " m, c = " << std::sqrt(c2) << " m/s)";
    if (!scene_.self_gravity && ratio > 1e-2)
      std::fprintf(stderr, "%s: warning: no [self_gravity] although it matters here: %s\n",
                   options_.program.c_str(), m_text.str().c_str());
    if (scene_.self_gravity && ratio < 1e-6)
      std::fprintf(stderr, "%s: warning: [self_gravity] is on but negligible here: %s\n",
                   options_.program.c_str(), m_text.str().c_str());
    warn_about_strength(mass, radius);
  }

  // Issue 21: a body held by its rock's strength more than by gravity, run as a fluid. The
  // central lithostatic pressure of a uniform body, (2 pi / 3) G rho^2 R^2, below its solids'
  // (mass-weighted) yield strength says strength shapes it: basalt (Y = 3.5 GPa) below
  // ~1850 km. Said when most of the mass is solid and [strength] is off. R is half the
  // particles' extent (an impact set-up's pair spans more: the advice then errs on silence).
  void warn_about_strength(double mass, double radius) const {
    if (scene_.strength || !p_.has(Field::material_id)) return;
    const auto m = p_.real(Field::mass);
    const auto mat = p_.integer(Field::material_id);
    parallel::ExactSum solid_sum, yield_sum;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const eos::SolidParams& s = recipe_.materials().material(mat[i]).solid;
      if (!s.is_solid() || !(s.yield_strength > 0)) continue;
      solid_sum.add(m[i]);
      yield_sum.add(m[i] * s.yield_strength);
    }
    comm_.sum(solid_sum);
    comm_.sum(yield_sum);
    const double solid_mass = solid_sum.value();
    double yield = yield_sum.value();
    if (!(solid_mass > 0.5 * mass)) return;
    yield /= solid_mass;
    const double rho = mass / (4.0 / 3.0 * constants::pi * radius * radius * radius);
    const double G = scene_.self_gravity ? scene_.self_gravity->solver.G : constants::G;
    const double central = 2.0 * constants::pi / 3.0 * G * rho * rho * radius * radius;
    if (central < yield)
      std::fprintf(stderr,
                   "%s: warning: no [strength] although it matters here: the central "
                   "lithostatic pressure (2 pi/3) G rho^2 R^2 = %.3g Pa (R = %.3g m, rho = "
                   "%.4g kg/m^3) is below the solids' yield strength %.3g Pa\n",
                   options_.program.c_str(), central, radius, rho, yield);
  }

  // ---- loud numerical trouble ------------------------------------------------------
  // A bad value on any rank stops every rank, with the first rank's message.
  void check_state(const char* when) { stop_if(state_problem(when)); }

  // Ends the run (fail) if any rank met a `problem` (non-empty), on every rank together with
  // the first rank's message. Collective.
  void stop_if(const std::string& problem) {
    const std::string first = comm_.first_message(problem);
    if (!first.empty()) fail(first);
  }

  std::string state_problem(const char* when) const {
    const std::size_t n = p_.size();
    const auto x = std::as_const(p_).vec(Field::position);
    const auto v = std::as_const(p_).vec(Field::velocity);
    const auto a = std::as_const(p_).vec(Field::acceleration);
    std::size_t bad = n;
    std::string what;
    for (std::size_t i = 0; i < n && bad == n; ++i)
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(x[c][i]) || !std::isfinite(v[c][i]) || !std::isfinite(a[c][i])) {
          bad = i;
          what = !std::isfinite(x[c][i])   ? "position is " + fmt("%g", x[c][i])
                 : !std::isfinite(v[c][i]) ? "velocity is " + fmt("%g", v[c][i])
                                           : "acceleration is " + fmt("%g", a[c][i]);
          break;
        }
    if (bad == n && scene_.hydro) {
      const auto rho = std::as_const(p_).real(Field::density);
      const auto u = std::as_const(p_).real(Field::internal_energy);
      const auto h = std::as_const(p_).real(Field::smoothing_length);
      const auto P = std::as_const(p_).real(Field::pressure);
      const bool has_mat = p_.has(Field::material_id);
      const auto mat =
          has_mat ? std::as_const(p_).integer(Field::material_id) : std::span<const std::int64_t>{};
      const auto lowest_u = [&](std::size_t i) {  // the kicks' floor (Leapfrog)
        return has_mat ? recipe_.materials().lowest_internal_energy(mat[i], rho[i]) : 0.0;
      };
      for (std::size_t i = 0; i < n; ++i) {
        if (!(rho[i] > 0) || !std::isfinite(rho[i]))
          what = "density is " + fmt("%g", rho[i]);
        else if (!std::isfinite(u[i]))
          what = "internal energy is " + fmt("%g", u[i]);
        else if (!(u[i] >= lowest_u(i)))
          what = "internal energy is " + fmt("%g", u[i]) + " J/kg, below its floor " +
                 fmt("%g", lowest_u(i)) + " J/kg";
        else if (!(h[i] > 0) || !std::isfinite(h[i]))
          what = "smoothing length is " + fmt("%g", h[i]);
        else if (!std::isfinite(P[i]))
          what = "pressure is " + fmt("%g", P[i]);
        else
          continue;
        bad = i;
        break;
      }
    }
    if (bad == n) return {};
    const auto id = p_.integer(Field::particle_id);
    // A non-finite acceleration is often another particle's doing: one whose speed is above
    // the speed of light, or whose square overflows, makes every pair term it enters NaN.
    // Blame that particle, not the first victim in memory order (issue 25, item 12).
    if (what.rfind("acceleration", 0) == 0) {
      std::size_t fastest = 0;
      double v2_max = -1;
      for (std::size_t i = 0; i < n; ++i) {
        const double v2 = v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
        if (!(v2 <= v2_max)) {  // an overflowed (inf) square wins
          v2_max = v2;
          fastest = i;
          if (!std::isfinite(v2)) break;
        }
      }
      const double c = constants::speed_of_light;
      if (!std::isfinite(v2_max) || v2_max > c * c) {
        const double speed =
            std::max({std::abs(v.x[fastest]), std::abs(v.y[fastest]), std::abs(v.z[fastest])});
        what = "speed " + fmt("%g", std::isfinite(v2_max) ? std::sqrt(v2_max) : speed) +
               " m/s, above the speed of light: the forces it enters are not finite (particle "
               "ID " +
               std::to_string(id[bad]) + "'s " + what + ")";
        bad = fastest;
      }
    }
    std::ostringstream m;
    m << "particle ID " << id[bad] << " (material "
      << (p_.has(Field::material_id) ? p_.integer(Field::material_id)[bad] : 0) << "): " << what
      << " at step " << step_ << ", t = " << time_ << " s (" << when << ")";
    return m.str();
  }

  std::string collapse_message(double dt, double floor, std::size_t particle) const {
    std::ostringstream m;
    m << "time step collapsed to " << dt << " s, below the floor " << floor << " s";
    // Without run.dt_min the floor is 1e-12 of t_end: say so, or t_end = 1e300 reads as a
    // step of 1e-3 s that "collapsed" (issue 25, item 12).
    if (scene_.run.dt_min > 0)
      m << " (run.dt_min)";
    else
      m << " (1e-12 of t_end: more than 1e12 steps to go; run.dt_min sets the floor)";
    m << " at step " << step_ << ", t = " << time_ << " s; limiting particle ID "
      << p_.integer(Field::particle_id)[particle];
    return m.str();
  }

  std::size_t limiting_particle() const { return recipe_.limiting_particle(p_); }

  [[noreturn]] void fail(const std::string& message) {
    std::string where;
    try {
      where = write_snapshot_now();
    } catch (const std::exception& e) {
      where = std::string("(the last snapshot could not be written: ") + e.what() + ")";
    }
    if (in_memory()) throw NumericalError(message + " (run in memory: no snapshot written)");
    throw NumericalError(message + "; last state written to " + where);
  }

  // ---- outputs ----------------------------------------------------------------------
  std::string snapshot_path(int index) const {
    char name[32];
    std::snprintf(name, sizeof name, "snapshot_%04d.h5", index);
    return scene_.run.output_dir + "/" + name;
  }

  Parameters run_parameters() const {
    auto params = scene_.parameters;
    params.emplace_back("run:scene_file", scene_.path);
    params.emplace_back("run:effects", [&] {
      std::string e;
      for (const auto& s : scene_.effects()) e += (e.empty() ? "" : ",") + s;
      return e.empty() ? std::string("none") : e;
    }());
    return params;
  }

  bool in_memory() const { return !options_.write_files; }

  std::string write_snapshot_now() {
    // Pools in particle order: a file's layout does not depend on the run's history (nor on
    // the ranks that held the particles).
    p_.compact_pools();
    io::Snapshot frame;
    frame.header = header_;
    frame.header.time = time_;
    frame.parameters = run_parameters();
    std::vector<Field> excluded;
    if (scene_.self_gravity && !scene_.self_gravity->write_potential)
      excluded.push_back(Field::potential);
    const std::string target = snapshot_path(snapshot_index_++);
    if (comm_.distributed() && options_.on_output) {
      // A run in memory hands the particles to its caller on rank 0 (the other ranks' callers
      // get nothing), in rank order: the global (key, ID) order, the serial run's.
      const Particles all = parallel::gather_to_root(p_, comm_);
      if (comm_.root()) {
        frame.particles = io::written_fields(all, excluded);
        options_.on_output(frame);
        frame.particles = Particles{};
      }
    } else if (options_.on_output) {
      frame.particles = io::written_fields(p_, excluded);
      options_.on_output(frame);
      frame.particles = Particles{};
    }
    // Over ranks every rank writes its rows of the one file (parallel/snapshot_output.hpp).
    if (!in_memory()) write_particles(target, std::move(frame), p_, {}, excluded, comm_);
    ++snapshots_written_;
    return target;
  }

  void write_due_snapshot() {
    // With time bins, outputs fall only on the full synchronisation that ends an interval.
    if (binned() && bins_.now() != max_ticks && step_ > 0) return;
    if (time_ < just_below(next_snapshot_time_, 1e-12) && time_ < scene_.run.t_end * (1 - 1e-14))
      return;
    {
      write_snapshot_now();
      const double every = scene_.run.snapshot_every;
      next_snapshot_time_ = every > 0 ? next_snapshot_time_ + every : scene_.run.t_end;
      if (next_snapshot_time_ > scene_.run.t_end) next_snapshot_time_ = scene_.run.t_end;
      if (time_ >= scene_.run.t_end * (1 - 1e-14))
        next_snapshot_time_ = std::numeric_limits<double>::infinity();
    }
  }

  void write_checkpoint() {
    auto t = timer_.time(Phase::io);
    p_.compact_pools();
    RunState r;
    r.step = step_;
    r.time = time_;
    r.next_snapshot_time = next_snapshot_time_;
    r.snapshot_index = snapshot_index_;
    r.initial = initial_;
    r.gravity_time_step = recipe_.gravity_time_step();
    if (binned()) {
      r.bins_t_begin = bins_.timeline().t_begin();
      r.bins_t_end = bins_.timeline().t_end();
      r.bins_now = bins_.now();
    }
    integrator::write_checkpoint(scene_.run.output_dir + "/checkpoint.h5", header_,
                                 run_parameters(), r, p_, comm_);
  }

  void track_drift(const Conserved& now) {
    drift_.add(now, initial_, [&] { return extent(); });
  }

  double extent() const {
    const BoundingBox b =
        parallel::global_bounding_box(std::as_const(p_).vec(Field::position), comm_);
    return std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
  }

  // ---- over ranks (parallel/, issue 22) ----------------------------------------------
  bool progress() const { return options_.progress && comm_.root(); }
  std::size_t particles() const {
    return static_cast<std::size_t>(comm_.sum(static_cast<std::int64_t>(p_.size())));
  }

  // Each rank holds a share of the initial state (its rows of the file, or the whole
  // state, of which it keeps every P-th particle); the first decomposition moves the
  // particles to their domains. What the distributed step does not
  // do yet is refused, in one message.
  void start_distributed() {
    std::string missing;
    auto refuse = [&](bool unsupported, const char* what) {
      if (unsupported) missing += (missing.empty() ? "" : ", ") + std::string(what);
    };
    refuse(!scene_.hydro && !scene_.self_gravity, "scenes without [hydro] or [self_gravity]");
    refuse(scene_.self_gravity && scene_.self_gravity->solver.mode == gravity::GravityMode::fmm,
           "[self_gravity] mode = \"fmm\" (the tree code and direct summation run over ranks)");
    if (!missing.empty())
      throw InputError(scene_.path, "runs over " + std::to_string(comm_.size()) +
                                        " MPI ranks do not support " + missing +
                                        " yet (issue 22): run one process");
    if (!options_.initial_is_share) {  // the whole state on every rank: keep a share
      std::vector<std::uint8_t> mine(p_.size());
      const auto P = static_cast<std::size_t>(comm_.size());
      for (std::size_t i = 0; i < mine.size(); ++i)
        mine[i] = i % P == static_cast<std::size_t>(comm_.rank()) ? 1 : 0;
      p_.select(mine);
    }
    parallel::DomainOptions options;
    for (int c = 0; c < 3; ++c)
      if (recipe_.boundary().periodic[c]) options.period[c] = recipe_.boundary().length[c];
    domain_.emplace(comm_, options);
    recipe_.set_domain(&*domain_);
    recipe_.finish_start(p_, comm_);
  }

  parallel::Communicator comm_ = parallel::Communicator::world();
  std::optional<parallel::Domain> domain_;
  const scene::Scene& scene_;
  RunOptions options_;
  Particles p_;
  io::SnapshotHeader header_;
  double time_ = 0;
  long step_ = 0;
  int snapshot_index_ = 0;
  int snapshots_written_ = 0;
  double next_snapshot_time_ = 0;
  bool resumed_ = false;
  Conserved initial_;
  DriftTracker drift_;
  StepRecipe recipe_;
  Leapfrog leapfrog_;
  PhaseTimer timer_;
  std::array<long, step_limit_count> steps_limited_by_{};  // this process's steps
  double updates_global_ = 0;  // N per step: what one global step would have updated
  TimeBins bins_;
  std::vector<std::uint8_t> mask_, woken_, closing_;  // scratch of the binned steps
  std::vector<double> offsets_, halves_, wanted_, opening_, correction_;
};

}  // namespace

RunSummary run_scene(const scene::Scene& scene, io::Snapshot initial, const RunOptions& options) {
  Simulation sim(scene, std::move(initial), options);
  return sim.run();
}

RunSummary resume_scene(const scene::Scene& scene, const RunOptions& options) {
  const std::string path = options.resume_dir + "/checkpoint.h5";
  io::ReadOptions ro;
  ro.required = {Field::position, Field::velocity, Field::mass};
  // Over ranks each reads its share of the checkpoint's rows, whatever rank count wrote it.
  const auto world = parallel::Communicator::world();
  ro.share_index = static_cast<std::size_t>(world.rank());
  ro.share_count = static_cast<std::size_t>(world.size());
  io::Snapshot state;
  parallel::agreed(world, [&] { state = io::read_snapshot(path, ro); });
  RunOptions share_options = options;
  share_options.initial_is_share = world.distributed();
  scene::Scene s = scene;
  s.run.output_dir = options.resume_dir;
  if (state.header.time >= s.run.t_end * (1 - 1e-14))
    throw InputError(options.resume_dir,
                     "the run has reached its t_end = " + format_number(s.run.t_end, 9) +
                         " s: nothing to resume (extend it with --set "
                         "run.t_end=LATER)");
  // With time bins, a particle mid-step continues from its state at the step's beginning;
  // checkpoints written before those copies were kept (2026-12-16) lack them, and the set-up
  // below would allocate them as zeros: refuse instead of continuing wrongly.
  if (s.run.time_bins && state.particles.has(Field::step_begin)) {
    auto missing = [&](bool needed, Field f) {
      if (needed && !state.particles.has(f))
        throw InputError(path, "[run] time_bins: the checkpoint has no " +
                                   std::string(info(f).swift_name) + " (" +
                                   std::string(info(f).description) +
                                   "), which the run needs to continue exactly; it was written "
                                   "by an older version: rerun from the initial conditions");
    };
    missing(s.strength.has_value(), Field::deviatoric_stress_half);
    missing(s.hydro && s.hydro->density_estimate == physics::DensityEstimate::continuity,
            Field::density_half);
  }
  auto params = state.parameters;
  Simulation sim(s, std::move(state), share_options);
  sim.restore_run_state(params);
  return sim.run();
}

}  // namespace sph::integrator
