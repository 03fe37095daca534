// Settling a placed body with libsph's own run loop (relax.hpp for the method and defaults).
#include "sph/icgen/relax.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <system_error>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/core/sfc.hpp"
#include "sph/icgen/spin_body.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::icgen {
namespace {

namespace fs = std::filesystem;

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17e", x);  // always a TOML float
  return buf;
}

std::array<double, 3> centre_of_mass(const Particles& p) {
  const auto x = p.vec(Field::position);
  const auto m = p.real(Field::mass);
  double c[3] = {0, 0, 0}, mt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int k = 0; k < 3; ++k) c[k] += m[i] * x[k][i];
    mt += m[i];
  }
  return {c[0] / mt, c[1] / mt, c[2] / mt};
}

/// RMS speed about the centre-of-mass velocity (a drifting body is not an unsettled one) and,
/// with omega != 0, in the frame rotating at omega about z through the centre of mass.
double rms_speed(const Particles& p, double omega = 0) {
  const auto v = p.vec(Field::velocity);
  const auto m = p.real(Field::mass);
  const auto c = centre_of_mass(p);
  const auto x = p.vec(Field::position);
  double mv[3] = {0, 0, 0}, mt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int k = 0; k < 3; ++k) mv[k] += m[i] * v[k][i];
    mt += m[i];
  }
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rot[3] = {-omega * (x.y[i] - c[1]), omega * (x.x[i] - c[0]), 0.0};
    for (int k = 0; k < 3; ++k) s += std::pow(v[k][i] - mv[k] / mt - rot[k], 2);
  }
  return std::sqrt(s / static_cast<double>(std::max<std::size_t>(p.size(), 1)));
}

/// Mass-weighted mean of the particles' sound speeds (as the settling run's EOS gave them);
/// 0 if the snapshot has none.
double mean_sound_speed(const Particles& p) {
  return p.has(Field::sound_speed) ? mass_weighted_mean(p, Field::sound_speed) : 0.0;
}

}  // namespace

Particles with_sph_density(const Particles& body, double eta, scene::DensityEstimate estimate,
                           physics::DensityStats* stats) {
  Particles p = body;
  sort_by_morton(p);
  for (Field f :
       {Field::grad_h, Field::velocity_divergence, Field::velocity_curl, Field::neighbour_count})
    p.require(f);
  tree::NeighbourSearch search;
  scene::HydroConfig cfg;
  cfg.eta = eta;
  cfg.density_estimate = estimate;
  const physics::DensityStats st = physics::compute_density(p, search, cfg, 3);
  if (stats) *stats = st;
  return p;
}

ShellQuality shell_density_quality(const Particles& p, const Profile& profile,
                                   const BodyLayout& layout, double criterion, double kernel_gamma,
                                   const SpinProfile* spin) {
  ShellQuality q;
  const std::size_t ns = layout.shells.size();
  if (ns < 2 || p.empty()) return q;
  const auto c = centre_of_mass(p);
  const auto x = p.vec(Field::position);
  const auto rho = p.real(Field::density);
  const auto h = p.real(Field::smoothing_length);
  const auto mat = p.integer(Field::material_id);
  std::vector<double> outer(ns);
  for (std::size_t s = 0; s < ns; ++s) outer[s] = layout.shells[s].r_outer;
  std::vector<double> sum_sph(ns, 0), sum_ref(ns, 0), sum_h(ns, 0), sum_r(ns, 0);
  std::vector<std::size_t> count(ns, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = spin ? equivalent_radius(*spin, x.x[i] - c[0], x.y[i] - c[1], x.z[i] - c[2])
                          : std::sqrt(std::pow(x.x[i] - c[0], 2) + std::pow(x.y[i] - c[1], 2) +
                                      std::pow(x.z[i] - c[2], 2));
    std::size_t s =
        static_cast<std::size_t>(std::upper_bound(outer.begin(), outer.end(), r) - outer.begin());
    s = std::min(s, ns - 1);
    // The particle's own layer: its material's (the shell's, if several layers share it).
    int layer = layout.shells[s].layer;
    if (profile.material_ids[static_cast<std::size_t>(layer)] != mat[i])
      for (std::size_t l = 0; l < profile.material_ids.size(); ++l)
        if (profile.material_ids[l] == mat[i]) {
          layer = static_cast<int>(l);
          break;
        }
    sum_sph[s] += rho[i];
    sum_ref[s] += profile.at(r, layer).rho;
    sum_h[s] += h[i];
    sum_r[s] += r;
    ++count[s];
  }
  double worst = -1, worst_interior = -1;
  for (std::size_t s = 0; s < ns; ++s) {
    if (count[s] == 0) continue;
    const double err = sum_sph[s] / sum_ref[s] - 1;
    const bool ok = std::abs(err) <= criterion;
    const double r_mean = sum_r[s] / static_cast<double>(count[s]);
    const double H = kernel_gamma * sum_h[s] / static_cast<double>(count[s]);
    const BodyShell& sh = layout.shells[s];
    ShellZone zone = ShellZone::interior;
    for (std::size_t l = 0; l + 1 < profile.layer_radii.size(); ++l) {
      const double rb = profile.layer_radii[l];
      if (sh.r_inner - H < rb && rb < sh.r_outer + H) zone = ShellZone::near_boundary;
    }
    if (s + 1 == ns || profile.radius - sh.r_outer <= H) zone = ShellZone::near_surface;
    q.radius.push_back(r_mean);
    q.error.push_back(err);
    q.layer.push_back(sh.layer);
    q.count.push_back(count[s]);
    q.zone.push_back(zone);
    if (zone == ShellZone::interior) {
      ++q.interior_checked;
      q.interior_within += ok;
      if (std::abs(err) > worst_interior) {
        worst_interior = std::abs(err);
        q.interior_worst_error = err;
        q.interior_worst_radius = r_mean;
        q.interior_worst_layer = sh.layer;
      }
    }
    if (s + 1 == ns) continue;  // the outermost is listed, never counted (relax.hpp)
    ++q.shells_checked;
    q.shells_within += ok;
    if (std::abs(err) > worst) {
      worst = std::abs(err);
      q.worst_error = err;
      q.worst_radius = r_mean;
      q.worst_layer = sh.layer;
    }
  }
  return q;
}

scene::Scene body_scene(const BodySceneSpec& spec) {
  scene::Scene sc;
  sc.path = spec.name;
  sc.directory = ".";
  sc.run.t_end = spec.t_end;
  sc.run.snapshot_every = spec.snapshot_every;
  sc.run.checkpoint_every = 0;
  scene::HydroConfig hydro;
  hydro.kernel = kernels::KernelType::wendland_c2;
  hydro.eta = spec.eta;
  hydro.cfl = spec.cfl;
  hydro.density_estimate = spec.density_estimate;
  sc.hydro = hydro;
  scene::ArtificialViscosityConfig av;
  av.alpha = spec.av_alpha;
  av.beta = spec.av_beta;
  av.balsara = true;
  sc.artificial_viscosity = av;
  scene::GravityConfig g;
  g.solver.mode = gravity::GravityMode::tree;
  g.solver.theta = spec.opening_angle;
  g.kernel_softening = true;
  g.solver.G = constants::G;
  sc.self_gravity = g;
  if (spec.damping_timescale > 0) {
    scene::DampingConfig d;
    d.timescale = spec.damping_timescale;
    d.hold_internal_energy = true;
    d.angular_velocity = spec.angular_velocity;
    sc.damping = d;
  }
  return sc;
}

long run_body_scene(scene::Scene sc, const Particles& body, const Profile& profile, bool progress,
                    const std::string& program, const std::string& work_dir,
                    const std::function<void(const io::Snapshot&)>& on_output) {
  io::Snapshot initial;
  initial.particles = body;
  const double box = 4.0 * profile.radius;
  initial.header.box_size = {box, box, box};
  initial.header.dimension = 3;
  integrator::RunOptions ro;
  ro.progress = progress;
  ro.program = program;
  ro.on_output = on_output;
  ro.write_files = !work_dir.empty();
  ro.overwrite = true;  // the work folder is icgen's own
  if (ro.write_files) {
    fs::create_directories(work_dir);
    sc.run.output_dir = work_dir;
  }
  return integrator::run_scene(sc, std::move(initial), ro).steps;
}

RelaxReport relax_body(Particles& body, const Profile& profile, const BodyLayout& layout,
                       const RelaxOptions& o) {
  if (!(o.relax_time > 0))
    throw InputError("--relax-time", "must be > 0 dynamical times (got " + num(o.relax_time) + ")");
  if (!(o.damping_timescale > 0))
    throw InputError("--relax-damping",
                     "must be > 0 dynamical times (got " + num(o.damping_timescale) + ")");
  const auto start = std::chrono::steady_clock::now();
  const double G = constants::G;
  RelaxReport rep;
  rep.t_dyn = std::sqrt(std::pow(profile.radius, 3) / (G * profile.mass));
  rep.v_esc = std::sqrt(2 * G * profile.mass / profile.radius);
  rep.relax_time = o.relax_time * rep.t_dyn;
  rep.damping_timescale = o.damping_timescale * rep.t_dyn;
  const double gamma = kernels::kernel_gamma(kernels::KernelType::wendland_c2, 3);
  const double omega = o.spin ? o.spin->angular_velocity : 0.0;
  rep.before = shell_density_quality(with_sph_density(body, o.eta, o.density_estimate), profile,
                                     layout, o.density_criterion, gamma, o.spin);

  BodySceneSpec spec =
      body_scene_spec(o, "icgen body --relax (built-in scene)", rep.relax_time, rep.t_dyn);
  spec.damping_timescale = rep.damping_timescale;
  spec.angular_velocity = omega;
  // The RMS speed after each t_dyn (the snapshots after the initial one), and the last state.
  io::Snapshot last;
  long outputs = 0;
  rep.steps =
      run_body_scene(body_scene(spec), body, profile, o.progress, "icgen relax", o.work_dir,
                     [&](const io::Snapshot& s) {
                       if (outputs++ > 0)
                         rep.rms_history.push_back(rms_speed(s.particles, omega) / rep.v_esc);
                       last = s;
                     });
  rep.particle_steps = static_cast<double>(rep.steps) * static_cast<double>(body.size());
  // Over MPI ranks the settled body reached rank 0 only, which reports and writes it.
  if (!parallel::Communicator::world().root()) return rep;
  if (outputs == 0) throw NumericalError("icgen body --relax: the settling run gave no snapshot");
  rep.rms_speed = rms_speed(last.particles, omega);
  rep.sound_speed = mean_sound_speed(last.particles);
  rep.after =
      shell_density_quality(last.particles, profile, layout, o.density_criterion, gamma, o.spin);
  rep.after_standard_sum =
      o.density_estimate == scene::DensityEstimate::standard
          ? rep.after
          : shell_density_quality(
                with_sph_density(last.particles, o.eta, scene::DensityEstimate::standard), profile,
                layout, o.density_criterion, gamma, o.spin);

  // Still (or in solid-body rotation about z), centred: velocities to zero, centre of mass at the
  // origin.
  body = std::move(last.particles);
  const auto c = centre_of_mass(body);
  auto x = body.vec(Field::position);
  auto v = body.vec(Field::velocity);
  for (int k = 0; k < 3; ++k) {
    for (auto& xi : x[k]) xi -= c[static_cast<std::size_t>(k)];
    std::fill(v[k].begin(), v[k].end(), 0.0);
  }
  if (omega != 0) set_solid_body_rotation(body, omega);
  rep.rms_met = rep.rms_speed < o.rms_criterion * rep.rms_scale();
  rep.density_met = rep.after.interior_met();
  rep.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

std::string format_relax_report(const RelaxReport& r, const RelaxOptions& o) {
  char b[1200];
  std::string s;
  std::snprintf(b, sizeof b,
                "icgen: relax: settled %.3g t_dyn (t_dyn = %.4g s, %.4g s) with damping tau = "
                "%.3g t_dyn, u held; %ld steps, %.4g particle-steps, %.2f s wall\n",
                o.relax_time, r.t_dyn, r.relax_time, o.damping_timescale, r.steps, r.particle_steps,
                r.wall_seconds);
  s += b;
  std::string hist;
  for (double h : r.rms_history) {
    std::snprintf(b, sizeof b, "%s%.2e", hist.empty() ? "" : " ", h);
    hist += b;
  }
  std::snprintf(
      b, sizeof b,
      "icgen: relax: RMS speed / v_esc = %.3e (v_esc = %.4g km/s); after each t_dyn: %s\n",
      r.rms_over_vesc(), r.v_esc / 1e3, hist.c_str());
  s += b;
  if (r.sound_speed > 0) {
    std::snprintf(b, sizeof b,
                  "icgen: relax: RMS speed / mean sound speed = %.3e (c = %.4g km/s = %.3g v_esc: "
                  "%s)\n",
                  r.rms_over_sound_speed(), r.sound_speed / 1e3,
                  r.v_esc > 0 ? r.sound_speed / r.v_esc : 0.0,
                  r.pressure_supported()
                      ? "held up by pressure rather than gravity, so stillness is judged by c"
                      : "held up by gravity, so stillness is judged by v_esc");
    s += b;
  }
  const std::string est = scene::density_estimate_name(o.density_estimate);
  // "placed:" and "relaxed:" lead their lines (bench/accuracy-cost reads them).
  auto shells = [&](const char* what, const std::string& estimate, const ShellQuality& q) {
    std::snprintf(b, sizeof b,
                  "icgen: relax: %s: shells (all but the outermost) with mean SPH density (%s "
                  "estimate) within %.3g%% of the profile: %zu/%zu (%.1f%%); interior shells (> H "
                  "from surface and layer boundaries): %zu/%zu; worst shell r = %.5g km (layer "
                  "%d) %+.2f%%\n",
                  what, estimate.c_str(), 100 * o.density_criterion, q.shells_within,
                  q.shells_checked, 100 * q.fraction(), q.interior_within, q.interior_checked,
                  q.worst_radius / 1e3, q.worst_layer, 100 * q.worst_error);
    s += b;
  };
  shells("placed", est, r.before);
  shells("relaxed", est, r.after);
  if (o.density_estimate != scene::DensityEstimate::standard)
    shells("relaxed, for comparison", "standard", r.after_standard_sum);
  // Every shell of one zone, or all of them, so that the worst is never the only number seen.
  auto table = [&](const ShellQuality& q, std::optional<ShellZone> only = std::nullopt) {
    std::string t;
    for (std::size_t k = 0; k < q.radius.size(); ++k) {
      if (only && q.zone[k] != *only) continue;
      std::snprintf(b, sizeof b, "%s%.0f:%d:%+.2f", t.empty() ? "" : " ", q.radius[k] / 1e3,
                    q.layer[k], 100 * q.error[k]);
      t += b;
    }
    return t;
  };
  s += std::string(
           "icgen: relax: shells are the placement's (each layer in shells about one "
           "particle spacing thick, none straddling a layer boundary), a particle in the "
           "one its radius about the centre of mass falls in") +
       (o.spin ? " (the volume-equivalent radius of its level spheroid)\n" : "\n");
  s += "icgen: relax: relaxed shell errors (r km:layer:%, " + est +
       " estimate): " + table(r.after) + "\n";
  if (o.density_estimate != scene::DensityEstimate::standard)
    s += "icgen: relax: relaxed shell errors (r km:layer:%, standard estimate): " +
         table(r.after_standard_sum) + "\n";
  // The relax criterion (relax.hpp), each part, then the shells kept out of it.
  const ShellQuality& q = r.after;
  std::snprintf(b, sizeof b,
                "icgen: relax: relax criterion: interior shells (> H from the surface and the "
                "layer boundaries) within %.3g%% of the profile (%s estimate): %zu/%zu, worst "
                "r = %.5g km (layer %d) %+.2f%%: %s; RMS speed %.3e %s < %.3g: %s\n",
                100 * o.density_criterion, est.c_str(), q.interior_within, q.interior_checked,
                q.interior_worst_radius / 1e3, q.interior_worst_layer, 100 * q.interior_worst_error,
                r.density_met ? "met" : "NOT met",
                r.rms_scale() > 0 ? r.rms_speed / r.rms_scale() : 0.0,
                r.pressure_supported() ? "of the mean sound speed" : "of v_esc", o.rms_criterion,
                r.rms_met ? "met" : "NOT met");
  s += b;
  s += "icgen: relax: near the surface (within H: standard SPH's density deficit at a free "
       "surface, a known limit, Kegerreis et al. 2019; not in the criterion; r km:layer:%): " +
       table(q, ShellZone::near_surface) + "\n";
  const std::string boundary = table(q, ShellZone::near_boundary);
  if (!boundary.empty())
    s += "icgen: relax: near a layer boundary (within H; not in the criterion; r km:layer:%): " +
         boundary + "\n";
  s += std::string("icgen: relax: relax criterion: ") + (r.criterion_met() ? "met" : "NOT met") +
       "\n";
  return s;
}

}  // namespace sph::icgen
