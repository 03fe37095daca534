// icgen body: a layered body of equal-mass particles in stretched-equal-area shells that follow
// a hydrostatic profile (sph/icgen/body.hpp for the method, PRODUCT.md for the contract).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/eos/materials.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/profile_check.hpp"
#include "sph/icgen/profile_options.hpp"
#include "sph/icgen/profile_output.hpp"
#include "sph/icgen/relax.hpp"
#include "sph/icgen/relax_plot.hpp"
#include "sph/icgen/spin_body.hpp"
#include "sph/icgen/spin_profile.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/physics/fracture/seeding.hpp"

namespace {

std::string g(double x) {
  return sph::format_number(x, 17);
}

struct BodyArgs {
  sph::icgen::ProfileOptions profile;
  std::size_t particles = 0;
  std::string kernel = "wendland_c2";
  double eta = 1.487;
  std::uint64_t seed = 1;
  bool relax = false;
  sph::icgen::RelaxOptions relax_options;
  bool quiet = false;
  bool flaws = false;
  std::int64_t flaw_seed = 1;
  std::string output, plot;
};

sph::app::Subcommand body_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "body",
      "a layered body of equal-mass particles on stretched equal-area shells "
      "(Kegerreis et al. 2019) following a hydrostatic profile (SWIFT snapshot)");
  auto a = std::make_shared<BodyArgs>();
  sph::icgen::add_profile_options(*cmd, a->profile);
  cmd->add_option("--particles", a->particles, "number of particles (about: per-layer rounding)")
      ->required();
  cmd->add_option("--kernel", a->kernel, "kernel the body is meant for (recorded)");
  cmd->add_option("--eta", a->eta, "h = eta (m/rho)^(1/3); 1.487: ~100 neighbours for Wendland C2");
  cmd->add_option("--seed", a->seed, "seed of the shells' random rotations");
  cmd->add_flag("--relax", a->relax,
                "settle the body with libsph (hydro, AV, self-gravity, velocity damping with u "
                "held) and report its quality on standard error");
  cmd->add_option("--relax-time", a->relax_options.relax_time,
                  "settling time in dynamical times sqrt(R^3/(G M)); 8: the slow global modes, "
                  "damped about critically, and the particle noise both decay by ~e^-8")
      ->check(sph::app::positive_number());
  cmd->add_option("--relax-damping", a->relax_options.damping_timescale,
                  "damping timescale in dynamical times (0.5: the fundamental modes about "
                  "critically damped)")
      ->check(sph::app::positive_number());
  cmd->add_flag("--quiet", a->quiet, "no progress lines while relaxing");
  cmd->add_flag("--flaws", a->flaws,
                "seed Weibull flaws (Benz & Asphaug 1995: N ln N per brittle layer) for "
                "[fracture]: NumFlaws, FirstFlawIndices, ActivationThresholds");
  cmd->add_option("--flaw-seed", a->flaw_seed, "seed of the flaws (recorded in the file)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--plot", a->plot,
                  "with --relax: draw the shells' density errors, placed and relaxed (PNG)")
      ->check(sph::app::not_standard_output());
  cmd->add_option("-o,--output", a->output, "snapshot file, '-' = standard output")->required();
  cmd->callback([a] {
    const auto kernel = sph::kernels::parse_kernel_type(a->kernel);
    const auto t0 = std::chrono::steady_clock::now();
    const sph::icgen::ProfileSpec spec = a->profile.spec();
    const sph::icgen::Profile spherical = sph::icgen::solve_profile(spec);
    // The profile's warnings (e.g. a layer on its vapour branch) as `icgen profile` gives them.
    for (const auto& w : sph::icgen::profile_warnings(spherical, spec)) sph::app::warn("icgen", w);
    // A spinning body is placed by its spherical equivalent, then stretched (spin_body.hpp).
    const std::optional<sph::icgen::SpinProfile> spin = a->profile.solve_spin(spec, spherical);
    const sph::icgen::Profile& p = spin ? spin->equivalent : spherical;
    const auto t1 = std::chrono::steady_clock::now();
    sph::icgen::BodyOptions o;
    o.particles = a->particles;
    o.eta = a->eta;
    o.seed = a->seed;
    const sph::icgen::BodyLayout layout = sph::icgen::plan_body_shells(p, a->particles);
    sph::io::Snapshot snap;
    snap.particles = sph::icgen::place_body(p, layout, o);
    if (spin) sph::icgen::spin_up_body(snap.particles, *spin);
    std::optional<sph::icgen::RelaxReport> relaxed;
    if (!a->plot.empty() && !a->relax)
      throw sph::InputError("--plot", "draws the relax report: give --relax too");
    if (a->relax) {
      if (kernel != sph::kernels::KernelType::wendland_c2)
        throw sph::InputError("--kernel",
                              "--relax settles with wendland_c2 (got " + a->kernel + ")");
      a->relax_options.eta = a->eta;
      a->relax_options.progress = !a->quiet;
      a->relax_options.spin = spin ? &*spin : nullptr;
      relaxed = sph::icgen::relax_body(snap.particles, p, layout, a->relax_options);
      // Over MPI ranks every rank placed the same body and settled its share; rank 0 holds
      // the settled body and writes it.
      if (!sph::parallel::Communicator::world().root()) return;
    }
    std::size_t flaws = 0;
    if (a->flaws)
      flaws = sph::physics::fracture::seed_flaws_by_material(
          snap.particles, sph::eos::Materials::with_builtins(), a->flaw_seed, "icgen body --flaws");
    const auto t2 = std::chrono::steady_clock::now();
    const double box = 4.0 * (spin ? spin->equatorial_radius : p.radius);
    snap.header.box_size = {box, box, box};
    snap.header.periodic = false;
    snap.header.dimension = 3;
    std::string layers, radii, masses;
    for (std::size_t i = 0; i < a->profile.layers.size(); ++i)
      layers += (i ? " " : "") + a->profile.layers[i];
    for (std::size_t i = 0; i < p.layer_radii.size(); ++i) {
      radii += (i ? " " : "") + g(p.layer_radii[i]);
      masses += (i ? " " : "") + g(layout.layer_particle_mass[i]);
    }
    snap.parameters = {
        {"icgen:command", "body"},
        {"body:method", "stretched equal area shells (Kegerreis et al. 2019)"},
        {sph::icgen::body_mass_key, g(p.mass)},
        {sph::icgen::body_radius_key, g(p.radius)},
        {"body:layers", layers},
        {"body:layer_radii", radii},
        {"body:layer_particle_masses", masses},
        {"body:surface_pressure", g(spec.surface_pressure)},
        {"body:surface_temperature", g(spec.surface_temperature)},
        {"body:thermal", a->profile.thermal},
        {"body:profile_tolerance", g(spec.tolerance)},
        {"body:particles_requested", std::to_string(a->particles)},
        {"body:particles", std::to_string(layout.particles)},
        {"body:shells", std::to_string(layout.shells.size())},
        {"body:kernel", std::string(sph::kernels::kernel_name(kernel))},
        {"body:eta", g(a->eta)},
        {"body:seed", std::to_string(a->seed)},
        {"body:relaxed", relaxed ? "true" : "false"},
    };
    if (a->flaws)
      snap.parameters.insert(snap.parameters.end(),
                             {{"body:flaws", std::to_string(flaws)},
                              {"body:flaw_seed", std::to_string(a->flaw_seed)}});
    if (spin) {
      std::string eq, po;
      for (std::size_t i = 0; i < spin->layer_equatorial_radii.size(); ++i) {
        eq += (i ? " " : "") + g(spin->layer_equatorial_radii[i]);
        po += (i ? " " : "") + g(spin->layer_polar_radii[i]);
      }
      snap.parameters.insert(snap.parameters.end(),
                             {{sph::icgen::body_spin_period_key, g(spin->period)},
                              {sph::icgen::body_spin_axis_key, "0 0 1"},
                              {"body:equatorial_radius", g(spin->equatorial_radius)},
                              {"body:polar_radius", g(spin->polar_radius)},
                              {"body:flattening", g(spin->flattening)},
                              {"body:J2", g(spin->J2)},
                              {"body:angular_momentum", g(spin->angular_momentum)},
                              {"body:layer_equatorial_radii", eq},
                              {"body:layer_polar_radii", po}});
    }
    if (relaxed) {
      const sph::icgen::RelaxReport& r = *relaxed;
      snap.parameters.insert(
          snap.parameters.end(),
          {{"relax:time_dynamical", g(a->relax_options.relax_time)},
           {"relax:damping_dynamical", g(a->relax_options.damping_timescale)},
           {"relax:t_dyn", g(r.t_dyn)},
           {"relax:rms_speed_over_vesc", g(r.rms_over_vesc())},
           {"relax:rms_speed_over_sound_speed", g(r.rms_over_sound_speed())},
           {"relax:shells_within_1pc",
            std::to_string(r.after.shells_within) + "/" + std::to_string(r.after.shells_checked)},
           {"relax:worst_shell_error", g(r.after.worst_error)},
           {"relax:steps", std::to_string(r.steps)},
           {"relax:particle_steps", g(r.particle_steps)}});
      std::cerr << sph::icgen::format_relax_report(r, a->relax_options);
      if (!a->plot.empty())
        sph::render::write_plot(sph::icgen::relax_plot(r, a->relax_options), a->plot);
    }
    sph::io::write_snapshot(a->output, snap);
    const auto t3 = std::chrono::steady_clock::now();
    auto sec = [](auto d) { return std::chrono::duration<double>(d).count(); };
    char line[320];
    std::snprintf(line, sizeof line,
                  "icgen: body: %zu particles (%zu requested) in %zu shells, M = %.6g kg, "
                  "R = %.6g km; profile %.2f s, placement%s %.2f s, write %.2f s\n",
                  layout.particles, a->particles, layout.shells.size(), p.mass, p.radius / 1e3,
                  sec(t1 - t0), relaxed ? " and relaxation" : "", sec(t2 - t1), sec(t3 - t2));
    std::cerr << line;
    if (spin) std::cerr << sph::icgen::spin_summary_line(*spin, "icgen: body");
    if (a->flaws)
      std::cerr << "icgen: body: " << flaws << " flaws (seed " << a->flaw_seed
                << "; brittle materials only)\n";
  });
});

}  // namespace
