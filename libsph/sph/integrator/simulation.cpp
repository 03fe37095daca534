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
#include "sph/core/phase_timer.hpp"
#include "sph/core/sfc.hpp"
#include "sph/eos/materials.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/integrator/diagnostics.hpp"
#include "sph/integrator/progress.hpp"
#include "sph/integrator/time_step.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/forces.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::integrator {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

std::string exact(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", x);  // hex float: exact round trip for checkpoints
  return b;
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

tree::Boundary boundary_of(const scene::Scene& s) {
  tree::Boundary b;
  if (!s.box) return b;
  for (int c = 0; c < 3; ++c) {
    const double L = s.box->periodic[static_cast<std::size_t>(c)];
    b.periodic[c] = L > 0;
    b.length[c] = L;
    b.lo[c] = 0;
  }
  return b;
}

class Simulation {
 public:
  Simulation(const scene::Scene& scene, io::Snapshot state, const RunOptions& options)
      : scene_(scene), options_(options), p_(std::move(state.particles)), time_(state.header.time),
        boundary_(boundary_of(scene)), search_(boundary_) {
    header_ = state.header;
    header_.periodic = boundary_.any_periodic();
    if (scene_.box)
      for (int c = 0; c < 3; ++c) header_.box_size[c] = scene_.box->periodic[c];
    header_.dimension = scene_.run.dimension;
    prepare_fields();
    prepare_materials();
    prepare_gravity();
  }

  void restore_run_state(const std::vector<std::pair<std::string, std::string>>& params) {
    auto get = [&](const std::string& key) -> std::string {
      for (const auto& [k, v] : params)
        if (k == key) return v;
      throw InputError(scene_.run.output_dir + "/checkpoint.h5",
                       "checkpoint lacks the run state '" + key + "'");
    };
    step_ = std::stol(get("checkpoint:step"));
    time_ = std::strtod(get("checkpoint:time").c_str(), nullptr);
    next_snapshot_time_ = std::strtod(get("checkpoint:next_snapshot_time").c_str(), nullptr);
    snapshot_index_ = std::stoi(get("checkpoint:snapshot_index"));
    initial_ = Conserved{};
    initial_.kinetic = std::strtod(get("checkpoint:E_kin0").c_str(), nullptr);
    initial_.internal = std::strtod(get("checkpoint:E_int0").c_str(), nullptr);
    initial_.potential = std::strtod(get("checkpoint:E_pot0").c_str(), nullptr);
    for (int c = 0; c < 3; ++c) {
      initial_.momentum[c] =
          std::strtod(get("checkpoint:p0_" + std::to_string(c)).c_str(), nullptr);
      initial_.angular_momentum[c] =
          std::strtod(get("checkpoint:L0_" + std::to_string(c)).c_str(), nullptr);
    }
    initial_.momentum_scale = std::strtod(get("checkpoint:p_scale0").c_str(), nullptr);
    gravity_dt_ = std::strtod(get("checkpoint:gravity_dt").c_str(), nullptr);
    resumed_ = true;
  }

  RunSummary run() {
    const auto start = clock_type::now();
    fs::create_directories(scene_.run.output_dir);
    DiagnosticsTable table(scene_.run.output_dir + "/diagnostics.tsv", resumed_ ? step_ : -1);
    if (!resumed_) {
      derivatives();
      check_state("initial state");
      if (options_.progress) warn_about_scales();
      initial_ = measure(p_);
      next_snapshot_time_ = time_;
      write_due_snapshot();
      table.write(step_, time_, 0.0, initial_, 0.0, 0.0, timer_.step());
    }
    const double t_end = scene_.run.t_end;
    const double dt_floor = scene_.run.dt_min > 0 ? scene_.run.dt_min : 1e-12 * t_end;
    auto last_checkpoint = clock_type::now();
    auto last_progress = clock_type::now();
    long steps_this_run = 0;
    double updates = 0;
    const double t_this_run = time_;  // where this process started (later than 0 on --resume)
    while (time_ < t_end * (1 - 1e-14)) {
      if (scene_.run.max_steps > 0 && step_ >= scene_.run.max_steps) break;
      timer_.new_step();
      const auto step_start = clock_type::now();
      auto [dt, limit] = time_step();
      // Land exactly on snapshot times and the end time.
      const double to_output = std::min(t_end - time_, next_snapshot_time_ - time_);
      if (to_output < dt) dt = to_output, limit = StepLimit::output;
      if (!(dt >= dt_floor) && time_ + dt < t_end * (1 - 1e-14) &&
          time_ + dt < next_snapshot_time_ * (1 - 1e-14))
        fail(collapse_message(dt, dt_floor));
      kick_drift(dt);
      derivatives();
      final_kick(dt);
      time_ += dt;
      ++step_;
      ++steps_this_run;
      ++steps_limited_by_[static_cast<std::size_t>(limit)];
      check_state("step");
      const double step_wall = std::chrono::duration<double>(clock_type::now() - step_start).count();
      updates += static_cast<double>(p_.size());
      const Conserved now = measure(p_);
      track_drift(now);
      {
        auto io = timer_.time(Phase::io);
        write_due_snapshot();
      }
      const double wall = std::chrono::duration<double>(clock_type::now() - start).count();
      table.write(step_, time_, dt, now, wall,
                  step_wall > 0 ? static_cast<double>(p_.size()) / step_wall : 0.0, timer_.step());
      if (scene_.run.checkpoint_every > 0 &&
          std::chrono::duration<double>(clock_type::now() - last_checkpoint).count() >=
              scene_.run.checkpoint_every) {
        table.flush();
        write_checkpoint();
        last_checkpoint = clock_type::now();
      }
      if (options_.progress &&
          std::chrono::duration<double>(clock_type::now() - last_progress).count() >= 5.0) {
        progress(wall, steps_this_run, t_this_run);
        last_progress = clock_type::now();
      }
    }
    table.flush();
    if (scene_.run.checkpoint_every > 0) write_checkpoint();
    RunSummary s;
    s.steps = step_;
    s.time = time_;
    s.wall_seconds = std::chrono::duration<double>(clock_type::now() - start).count();
    s.updates_per_second = s.wall_seconds > 0 ? updates / s.wall_seconds : 0;
    const Conserved end = measure(p_);
    track_drift(end);
    const double e_scale = std::abs(initial_.kinetic) + std::abs(initial_.internal) +
                           std::abs(initial_.potential);
    s.energy_drift = e_scale > 0 ? std::abs(end.total() - initial_.total()) / e_scale : 0;
    s.momentum_drift = max_momentum_drift_;
    s.angular_momentum_drift = max_angular_drift_;
    s.snapshots_written = snapshots_written_;
    s.steps_limited_by = steps_limited_by_;
    if (options_.progress) print_summary(s);
    return s;
  }

 private:
  // ---- set-up ------------------------------------------------------------------------
  void prepare_fields() {
    for (Field f : {Field::position, Field::velocity, Field::mass}) p_.require(f);
    if (!p_.has(Field::particle_id)) {
      p_.require(Field::particle_id);
      auto id = p_.integer(Field::particle_id);
      for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::int64_t>(i + 1);
    }
    p_.require(Field::acceleration);
    if (scene_.hydro) {
      for (Field f : {Field::smoothing_length, Field::internal_energy, Field::material_id,
                      Field::density, Field::pressure, Field::sound_speed,
                      Field::internal_energy_rate, Field::grad_h, Field::velocity_divergence,
                      Field::velocity_curl, Field::signal_velocity, Field::neighbour_count,
                      Field::velocity_half, Field::internal_energy_half})
        p_.require(f);
    } else {
      p_.require(Field::velocity_half);
    }
    if (scene_.self_gravity) p_.require(Field::potential);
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

  void prepare_materials() {
    if (!scene_.hydro) return;
    materials_ = eos::Materials::with_builtins();
    for (const auto& [id, entries] : scene_.materials) {
      eos::MaterialKeys keys;
      for (const auto& [k, v] : entries) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end && *end == '\0' && !v.empty())
          keys[k] = x;
        else
          keys[k] = v;
      }
      materials_.configure(id, keys, scene_.path + " [materials." + std::to_string(id) + "]",
                           scene_.directory);
    }
    materials_.require(p_.integer(Field::material_id), "initial conditions");
  }

  void prepare_gravity() {
    if (!scene_.self_gravity) return;
    const scene::GravityConfig& g = *scene_.self_gravity;
    gravity_.mode = g.mode == "direct" ? gravity::GravityMode::direct : gravity::GravityMode::tree;
    gravity_.theta = g.opening_angle;
    gravity_.relative_alpha = g.relative_criterion;
    gravity_.G = g.gravitational_constant;
    if (!g.kernel_softening) {
      gravity_.softening = gravity::SofteningKind::fixed;
      gravity_.epsilon = g.fixed_softening;
    } else {
      // Softening with the SPH kernel of each particle's h (Price & Monaghan 2007): the
      // cubic spline's own softened potential, Wendland C2's for the Wendland family and the
      // Gaussian (closest shape with a closed form).
      if (!p_.has(Field::smoothing_length))
        throw InputError(scene_.path,
                         "[self_gravity] softening = \"kernel\" needs smoothing lengths in the "
                         "initial conditions (or [hydro]); give a fixed softening length in m");
      const bool cubic = scene_.hydro && scene_.hydro->kernel == kernels::KernelType::cubic_spline;
      gravity_.softening =
          cubic ? gravity::SofteningKind::cubic_spline : gravity::SofteningKind::wendland_c2;
    }
  }

  // ---- the step recipe ---------------------------------------------------------------
  void derivatives() {
    // The relative opening criterion needs last step's total acceleration: it is still in the
    // acceleration field here; keep a copy that follows the Morton sort.
    const bool relative = scene_.self_gravity && gravity_.relative_alpha > 0 && step_ > 0;
    if (relative) {
      const auto a = std::as_const(p_).vec(Field::acceleration);
      prev_x_.assign(a.x.begin(), a.x.end());
      prev_y_.assign(a.y.begin(), a.y.end());
      prev_z_.assign(a.z.begin(), a.z.end());
    }
    if (scene_.hydro || (scene_.self_gravity && gravity_.mode == gravity::GravityMode::tree)) {
      auto t = timer_.time(Phase::sort);
      const auto order = sort_by_morton(p_);
      if (relative)
        for (auto* v : {&prev_x_, &prev_y_, &prev_z_}) {
          std::vector<double> sorted(order.size());
          for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = (*v)[order[i]];
          v->swap(sorted);
        }
    }
    if (scene_.hydro) {
      {
        auto t = timer_.time(Phase::density);
        try {
          density_stats_ =
              physics::compute_density(p_, search_, *scene_.hydro, scene_.run.dimension);
        } catch (const NumericalError& e) {
          std::ostringstream m;
          m << e.what() << " at step " << step_ << ", t = " << time_ << " s";
          fail(m.str());
        }
      }
      {
        auto t = timer_.time(Phase::eos);
        update_eos();
      }
      {
        auto t = timer_.time(Phase::forces);
        physics::ForceConfig fc;
        fc.hydro = &*scene_.hydro;
        fc.viscosity = scene_.artificial_viscosity ? &*scene_.artificial_viscosity : nullptr;
        fc.conductivity =
            scene_.artificial_conductivity ? &*scene_.artificial_conductivity : nullptr;
        fc.dimension = scene_.run.dimension;
        physics::compute_hydro_forces(p_, search_, fc);
      }
    } else {
      auto a = p_.vec(Field::acceleration);
      for (int c = 0; c < 3; ++c) std::fill(a[c].begin(), a[c].end(), 0.0);
    }
    if (scene_.self_gravity) {
      auto t = timer_.time(Phase::gravity);
      const std::size_t n = p_.size();
      for (auto* g : {&grav_x_, &grav_y_, &grav_z_}) g->assign(n, 0.0);
      const Particles& cp = p_;
      const std::span<const double> h =
          cp.has(Field::smoothing_length) ? cp.real(Field::smoothing_length)
                                          : std::span<const double>{};
      // Kernel softening with h from the density loop: the grad-h softening terms (gravity.hpp)
      // with its Omega and rho, so that the total energy is conserved while h changes.
      // Without hydro, or with fixed h, h does not follow the positions: no terms (exactly).
      gravity::GradHTerms grad_h;
      if (scene_.hydro && !scene_.hydro->fixed_h && scene_.run.dimension == 3 &&
          gravity_.softening != gravity::SofteningKind::fixed) {
        grad_h.omega = cp.real(Field::grad_h);
        grad_h.density = cp.real(Field::density);
        grad_h.kernel = scene_.hydro->kernel;
        grad_h.dimension = scene_.run.dimension;
      }
      const auto result = gravity::compute_gravity(
          cp.vec(Field::position), cp.real(Field::mass), h, gravity_,
          Vec3Span{grav_x_, grav_y_, grav_z_}, p_.real(Field::potential),
          relative ? ConstVec3Span{prev_x_, prev_y_, prev_z_} : ConstVec3Span{}, grad_h);
      (void)result;
      auto a = p_.vec(Field::acceleration);
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        a.x[i] += grav_x_[i];
        a.y[i] += grav_y_[i];
        a.z[i] += grav_z_[i];
      }
      gravity_dt_ = gravity::gravity_time_step(
          ConstVec3Span{grav_x_, grav_y_, grav_z_}, h, gravity_,
          scene_.self_gravity->time_step_factor);
    }
    if (scene_.damping) {
      auto t = timer_.time(Phase::integrate);
      // Velocity damping for settling bodies: dv/dt = -v / timescale.
      const double k = 1.0 / scene_.damping->timescale;
      auto a = p_.vec(Field::acceleration);
      const auto v = std::as_const(p_).vec(Field::velocity);
      const std::size_t n = p_.size();
      for (int c = 0; c < 3; ++c) {
        auto ac = a[c];
        const auto vc = v[c];
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) ac[i] -= k * vc[i];
      }
      if (scene_.damping->hold_internal_energy && p_.has(Field::internal_energy_rate)) {
        auto du = p_.real(Field::internal_energy_rate);
        std::fill(du.begin(), du.end(), 0.0);
      }
    }
  }

  void update_eos() {
    // Peak pressure: the running maximum of P over the EOS updates, from the IC's
    // PeakPressures (or a checkpoint's) when present, else from the first pressure here.
    const bool track = scene_.run.track_peak_pressure;
    const bool first = track && !p_.has(Field::peak_pressure);
    if (first) p_.require(Field::peak_pressure);
    const std::span<double> peak = track ? p_.real(Field::peak_pressure) : std::span<double>{};
    const auto rho = std::as_const(p_).real(Field::density);
    const auto u = std::as_const(p_).real(Field::internal_energy);
    const auto mat = std::as_const(p_).integer(Field::material_id);
    auto P = p_.real(Field::pressure);
    auto c = p_.real(Field::sound_speed);
    const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const eos::EosState s = materials_.state(mat[i], rho[i], u[i]);
      P[i] = s.P;
      c[i] = s.c;
      if (track) peak[i] = first ? s.P : std::max(peak[i], s.P);
    }
  }

  TimeStepCriteria criteria() const {
    TimeStepCriteria crit;
    if (!scene_.hydro) return crit;
    crit.cfl = scene_.hydro->cfl;
    crit.accel_factor = scene_.hydro->accel_factor;
    crit.u_change = scene_.hydro->u_change;
    crit.kernel_gamma = kernels::kernel_gamma(scene_.hydro->kernel, scene_.run.dimension);
    // u_floor = 1e-3 of the mass-weighted mean u (serial sum: thread-count independent).
    crit.u_floor = 1e-3 * mass_weighted_mean(p_, Field::internal_energy);
    return crit;
  }

  /// The step and what set it (the smallest criterion; ties go to the first in StepLimit).
  std::pair<double, StepLimit> time_step() const {
    const CriterionSteps c = global_criteria(p_, criteria(), scene_.hydro.has_value());
    double dt = c.cfl;
    StepLimit limit = StepLimit::cfl;
    auto take = [&](double d, StepLimit why) {
      if (d < dt) dt = d, limit = why;
    };
    take(c.acceleration, StepLimit::acceleration);
    take(c.energy, StepLimit::energy);
    if (scene_.self_gravity) take(gravity_dt_, StepLimit::gravity);
    take(scene_.run.dt_max, StepLimit::dt_max);
    if (!std::isfinite(dt)) {
      dt = scene_.run.snapshot_every > 0 ? scene_.run.snapshot_every : scene_.run.t_end - time_;
      limit = StepLimit::output;
    }
    return {dt, limit};
  }

  void kick_drift(double dt) {
    auto t = timer_.time(Phase::integrate);
    const std::size_t n = p_.size();
    auto x = p_.vec(Field::position);
    auto v = p_.vec(Field::velocity);
    auto vh = p_.vec(Field::velocity_half);
    const auto a = std::as_const(p_).vec(Field::acceleration);
    const double half = 0.5 * dt;
    for (int c = 0; c < 3; ++c) {
      auto xc = x[c], vc = v[c], vhc = vh[c];
      const auto ac = a[c];
      const bool wrap = boundary_.periodic[c];
      const double L = boundary_.length[c];
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        vhc[i] = vc[i] + half * ac[i];
        xc[i] += dt * vhc[i];
        if (wrap) xc[i] -= L * std::floor(xc[i] / L);
        vc[i] = vhc[i] + half * ac[i];  // predicted v at the end of the step
      }
    }
    if (scene_.hydro) {
      auto u = p_.real(Field::internal_energy);
      auto uh = p_.real(Field::internal_energy_half);
      const auto du = std::as_const(p_).real(Field::internal_energy_rate);
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        uh[i] = std::max(0.0, u[i] + half * du[i]);  // u >= 0 (see time_step.hpp)
        u[i] = std::max(0.0, uh[i] + half * du[i]);
      }
    }
  }

  void final_kick(double dt) {
    auto t = timer_.time(Phase::integrate);
    const std::size_t n = p_.size();
    const double half = 0.5 * dt;
    auto v = p_.vec(Field::velocity);
    const auto vh = std::as_const(p_).vec(Field::velocity_half);
    const auto a = std::as_const(p_).vec(Field::acceleration);
    for (int c = 0; c < 3; ++c) {
      auto vc = v[c];
      const auto vhc = vh[c], ac = a[c];
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) vc[i] = vhc[i] + half * ac[i];
    }
    if (scene_.hydro) {
      auto u = p_.real(Field::internal_energy);
      const auto uh = std::as_const(p_).real(Field::internal_energy_half);
      const auto du = std::as_const(p_).real(Field::internal_energy_rate);
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) u[i] = std::max(0.0, uh[i] + half * du[i]);
    }
  }

  // PRODUCT.md: warn where the scene's scales say an omitted effect matters or an included
  // one does not. The measure is the ratio of the gravitational to the pressure/sound-speed
  // scale, G M / (R c^2), with c the mass-weighted mean sound speed: above 1e-2 gravity
  // shapes the flow within a sound-crossing time; below 1e-6 it is negligible there.
  void warn_about_scales() const {
    if (!scene_.hydro || p_.empty()) return;
    const auto m = p_.real(Field::mass);
    const auto c = p_.real(Field::sound_speed);
    double mass = 0, c2 = 0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      mass += m[i];
      c2 += m[i] * c[i] * c[i];
    }
    c2 /= mass;
    const double radius = 0.5 * extent();
    if (!(c2 > 0) || !(radius > 0)) return;
    const double G = scene_.self_gravity ? scene_.self_gravity->gravitational_constant
                                         : constants::G;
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
  }

  // ---- loud numerical trouble ------------------------------------------------------
  void check_state(const char* when) {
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
      for (std::size_t i = 0; i < n; ++i) {
        if (!(rho[i] > 0) || !std::isfinite(rho[i])) what = "density is " + fmt("%g", rho[i]);
        else if (!(u[i] >= 0) || !std::isfinite(u[i])) what = "internal energy is " + fmt("%g", u[i]);
        else if (!(h[i] > 0) || !std::isfinite(h[i])) what = "smoothing length is " + fmt("%g", h[i]);
        else if (!std::isfinite(P[i])) what = "pressure is " + fmt("%g", P[i]);
        else continue;
        bad = i;
        break;
      }
    }
    if (bad == n) return;
    std::ostringstream m;
    m << "particle ID " << p_.integer(Field::particle_id)[bad] << " (material "
      << (p_.has(Field::material_id) ? p_.integer(Field::material_id)[bad] : 0) << "): " << what
      << " at step " << step_ << ", t = " << time_ << " s (" << when << ")";
    fail(m.str());
  }

  std::string collapse_message(double dt, double floor) const {
    std::ostringstream m;
    m << "time step collapsed to " << dt << " s, below the floor " << floor
      << " s (run.dt_min) at step " << step_ << ", t = " << time_ << " s; limiting particle ID "
      << p_.integer(Field::particle_id)[limiting_particle()];
    return m.str();
  }

  std::size_t limiting_particle() const {
    return argmin_time_step(p_, criteria(), scene_.hydro.has_value());
  }

  [[noreturn]] void fail(const std::string& message) {
    std::string where;
    try {
      where = write_snapshot_now();
    } catch (const std::exception& e) {
      where = std::string("(the last snapshot could not be written: ") + e.what() + ")";
    }
    throw NumericalError(message + "; last state written to " + where);
  }

  // ---- outputs ----------------------------------------------------------------------
  std::string snapshot_path(int index) const {
    char name[32];
    std::snprintf(name, sizeof name, "snapshot_%04d.h5", index);
    return scene_.run.output_dir + "/" + name;
  }

  std::vector<std::pair<std::string, std::string>> run_parameters() const {
    auto params = scene_.parameters;
    params.emplace_back("run:scene_file", scene_.path);
    params.emplace_back("run:effects", [&] {
      std::string e;
      for (const auto& s : scene_.effects()) e += (e.empty() ? "" : ",") + s;
      return e.empty() ? std::string("none") : e;
    }());
    return params;
  }

  std::string write_snapshot_now(const std::vector<Field>& extra = {}, const std::string& path = "") {
    io::Snapshot s;
    s.header = header_;
    s.header.time = time_;
    s.parameters = run_parameters();
    s.particles = std::move(p_);
    const std::string target = path.empty() ? snapshot_path(snapshot_index_++) : path;
    try {
      std::vector<Field> excluded;
      if (scene_.self_gravity && !scene_.self_gravity->write_potential)
        excluded.push_back(Field::potential);
      io::write_snapshot(target, s, extra, excluded);
    } catch (...) {
      p_ = std::move(s.particles);
      throw;
    }
    p_ = std::move(s.particles);
    if (path.empty()) ++snapshots_written_;
    return target;
  }

  void write_due_snapshot() {
    if (time_ < next_snapshot_time_ * (1 - 1e-12) && time_ < scene_.run.t_end * (1 - 1e-14)) return;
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
    // Every allocated field, internal ones included, plus the run state in exact hex floats:
    // a resumed run then repeats the uninterrupted one bit for bit.
    auto t = timer_.time(Phase::io);
    io::Snapshot s;
    s.header = header_;
    s.header.time = time_;
    s.parameters = run_parameters();
    s.parameters.emplace_back("checkpoint:step", std::to_string(step_));
    s.parameters.emplace_back("checkpoint:time", exact(time_));
    s.parameters.emplace_back("checkpoint:next_snapshot_time", exact(next_snapshot_time_));
    s.parameters.emplace_back("checkpoint:snapshot_index", std::to_string(snapshot_index_));
    s.parameters.emplace_back("checkpoint:E_kin0", exact(initial_.kinetic));
    s.parameters.emplace_back("checkpoint:E_int0", exact(initial_.internal));
    s.parameters.emplace_back("checkpoint:E_pot0", exact(initial_.potential));
    s.parameters.emplace_back("checkpoint:p_scale0", exact(initial_.momentum_scale));
    s.parameters.emplace_back("checkpoint:gravity_dt", exact(gravity_dt_));
    for (int c = 0; c < 3; ++c) {
      s.parameters.emplace_back("checkpoint:p0_" + std::to_string(c), exact(initial_.momentum[c]));
      s.parameters.emplace_back("checkpoint:L0_" + std::to_string(c),
                                exact(initial_.angular_momentum[c]));
    }
    s.particles = std::move(p_);
    const std::vector<Field> all = s.particles.fields();
    try {
      io::write_snapshot(scene_.run.output_dir + "/checkpoint.h5", s, all);
    } catch (...) {
      p_ = std::move(s.particles);
      throw;
    }
    p_ = std::move(s.particles);
  }

  void track_drift(const Conserved& now) {
    const double ps = std::max(initial_.momentum_scale, now.momentum_scale);
    double dp = 0, dl = 0, l0 = 0;
    for (int c = 0; c < 3; ++c) {
      dp += std::pow(now.momentum[c] - initial_.momentum[c], 2);
      dl += std::pow(now.angular_momentum[c] - initial_.angular_momentum[c], 2);
      l0 += std::pow(initial_.angular_momentum[c], 2);
    }
    if (ps > 0) max_momentum_drift_ = std::max(max_momentum_drift_, std::sqrt(dp) / ps);
    // Angular momentum drift relative to |L(0)|, or to the momentum scale times the extent
    // when the body starts without spin.
    const double l_scale = std::sqrt(l0) > 0 ? std::sqrt(l0) : ps * extent();
    if (l_scale > 0) max_angular_drift_ = std::max(max_angular_drift_, std::sqrt(dl) / l_scale);
  }

  double extent() const {
    const BoundingBox b = bounding_box(std::as_const(p_).vec(Field::position));
    return std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
  }

  void progress(double wall, long steps, double t_start) const {
    const Progress e = estimate_progress(time_, t_start, scene_.run.t_end, wall, steps);
    std::fprintf(stderr, "%s: %5.1f%%  t = %.4g s  step %ld  %.2f steps/s  %.3g updates/s  ETA %.0f s\n",
                 options_.program.c_str(), e.percent, time_, step_, e.steps_per_second,
                 e.steps_per_second * static_cast<double>(p_.size()), e.eta_seconds);
  }

  void print_summary(const RunSummary& s) const {
    std::fprintf(stderr, "%s: done: %ld steps to t = %.6g s in %.2f s wall, %.3g particle-updates/s\n",
                 options_.program.c_str(), s.steps, s.time, s.wall_seconds, s.updates_per_second);
    std::fprintf(stderr, "%s: conservation: energy %.3e, momentum %.3e, angular momentum %.3e (relative)\n",
                 options_.program.c_str(), s.energy_drift, s.momentum_drift,
                 s.angular_momentum_drift);
    std::string phases;
    double total = 0;
    for (double x : timer_.total()) total += x;
    for (std::size_t k = 0; k < phase_count; ++k)
      if (timer_.total()[k] > 0)
        phases += " " + std::string(phase_names[k]) + " " + fmt("%.2f", timer_.total()[k]) + "s (" +
                  fmt("%.0f", 100 * timer_.total()[k] / std::max(total, 1e-300)) + "%)";
    std::fprintf(stderr, "%s: wall time by phase:%s\n", options_.program.c_str(), phases.c_str());
    std::string limits;
    for (std::size_t k = 0; k < step_limit_count; ++k)
      if (s.steps_limited_by[k] > 0)
        limits += " " + std::string(step_limit_names[k]) + " " +
                  std::to_string(s.steps_limited_by[k]);
    if (!limits.empty())
      std::fprintf(stderr, "%s: steps set by:%s\n", options_.program.c_str(), limits.c_str());
  }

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
  double max_momentum_drift_ = 0, max_angular_drift_ = 0;
  tree::Boundary boundary_;
  tree::NeighbourSearch search_;
  eos::Materials materials_;
  PhaseTimer timer_;
  physics::DensityStats density_stats_;
  gravity::GravityConfig gravity_;
  double gravity_dt_ = std::numeric_limits<double>::infinity();
  std::array<long, step_limit_count> steps_limited_by_{};  // this process's steps
  std::vector<double> grav_x_, grav_y_, grav_z_;  // scratch: this step's gravity only
  std::vector<double> prev_x_, prev_y_, prev_z_;  // last step's total acceleration (relative criterion)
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
  io::Snapshot state = io::read_snapshot(path, ro);
  scene::Scene s = scene;
  s.run.output_dir = options.resume_dir;
  auto params = state.parameters;
  Simulation sim(s, std::move(state), options);
  sim.restore_run_state(params);
  return sim.run();
}

}  // namespace sph::integrator
