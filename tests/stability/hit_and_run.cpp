// Stability case 6 (issue 8, item 4): a grazing hit-and-run of two small differentiated bodies
// under self-gravity, debris flung far. Target: radius 1000 km, impactor 700 km, each 30%
// iron core (material 100) under a basalt mantle (103) by mass, isothermal 300 K, solved by
// solve_profile and placed by place_body (SEA shells, unrelaxed), ~1500 + ~500 particles.
// Orbit (assemble_impact): 1.5 v_esc at contact, impact parameter 0.8 (grazing), starting at
// 1.5 contact distances; run to the contact time plus 4000 s (~4 dynamical times), when the
// bodies have separated and debris is spread over several target radii.
// Tree gravity, opening angle 0.5, kernel softening. The hard part is the growing domain
// (the tree's root box follows the particles) and isolated debris: a particle with few
// neighbours grows h until it finds them (h solved with fixed neighbour number), which must
// neither stall the step nor run away. h_max behaviour: the scene's hydro.h_max is left
// unbounded (its default), so the test checks h itself: every particle's h, isolated debris
// included, solves h = eta (m / rho)^(1/3) with rho its own kernel sum (the fixed-neighbour-
// number relation the density loop iterates on, Newton to h_tolerance 1e-4: SWIFT's and
// Phantom's value, VALIDATION.md) to that tolerance, 1e-4, in every snapshot: an h that
// stalled, hit a cap or ran away breaks the relation; and every h below the extent of the
// particle cloud.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "sph/core/constants.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/impact.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/profile_options.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

io::Snapshot body(double radius_km, std::size_t particles, std::uint64_t seed, double& R) {
  icgen::ProfileOptions po;
  po.radius = radius_km;
  po.radius_unit = "km";
  po.layers = {"iron:0.3", "basalt:0.7"};
  const icgen::Profile profile = icgen::solve_profile(po.spec());
  icgen::BodyOptions bo;
  bo.particles = particles;
  bo.seed = seed;
  io::Snapshot s;
  s.particles = icgen::place_body(profile, bo);
  s.parameters = {{icgen::body_radius_key, std::to_string(profile.radius)},
                  {icgen::body_mass_key, std::to_string(profile.mass)}};
  R = profile.radius;
  return s;
}

TEST(StabilityHitAndRun, GrazingDifferentiatedBodiesTreeCopes) {
  double R_t = 0, R_i = 0;
  const io::Snapshot target = body(1000, 1500, 1, R_t);
  const io::Snapshot impactor = body(700, 500, 2, R_i);
  icgen::ImpactSetup setup;
  setup.speed = 1.5;
  setup.speed_unit = icgen::SpeedUnit::vesc;
  setup.impact_parameter = 0.8;
  setup.separation = 1.5;
  icgen::ImpactResult imp = icgen::assemble_impact(target, impactor, setup);
  const double t_end = imp.orbit.contact_time + 4000.0;
  const std::size_t n = imp.snapshot.particles.size();
  double h0_max = 0;
  for (double h : imp.snapshot.particles.real(Field::smoothing_length))
    h0_max = std::max(h0_max, h);

  test::TempDir dir;
  std::ostringstream text;
  text.precision(17);
  text << "[run]\nt_end = " << t_end << "\nsnapshot_every = " << t_end / 4
       << "\ncheckpoint_every = 0\n"
       << "[hydro]\nkernel = \"wendland_c2\"\neta = 1.487\ncfl = 0.2\n"
       << "[artificial_viscosity]\nalpha = 1.5\nbeta = 4.0\nbalsara = true\n"
       << "[self_gravity]\nmode = \"tree\"\nopening_angle = 0.5\nsoftening = \"kernel\"\n";
  scene::Scene scene = scene::parse_scene(text.str(), "hit_and_run.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = integrator::run_scene(scene, std::move(imp.snapshot), opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Bounds:
  //  - density in [1 kg/m^3, 3 rho0(iron) = 23.5e3]: the cores' ~8e3 kg/m^3 compressed by
  //    the impact by tens of per cent at most at 1.5 v_esc (~2 km/s); debris far out keeps
  //    a kernel sum of a few particle masses over a large h, far above 1 kg/m^3;
  //  - u in [-1e5, 1e7 J/kg]: the start is ~1e5 J/kg (300 K); the impact's specific kinetic
  //    energy is (2 km/s)^2 / 2 = 2e6 J/kg, 5x margin. Below: basalt may go below u = 0
  //    (Tillotson, floor -E0 eta^2/2 = -2.4e8 J/kg), where compressed particles of the
  //    unrelaxed bodies expand while their SPH du/dt and summed density disagree by a few per
  //    cent of P/rho ~ 3e5 J/kg (measured -2.9e4); -1e5 is the start's thermal energy;
  //  - dt >= 1 s: the gravity step f sqrt(eps / |a|) ~ 0.025 sqrt(1e5 m / 1 m/s^2) ~ 8 s
  //    and the CFL step ~ 0.4 H / v_sig ~ 40 s; isolated debris must not drag it down by
  //    more than the factor 8 a contact shock's signal speed can (v_sig ~ 3 c at 1.5 v_esc);
  //  - energy (kinetic + internal + potential) within 1e-3 of the initial |E| scale at every
  //    step: issue 3's level for the global step, which the validation gravity runs hold with
  //    tree gravity at theta 0.5 (VALIDATION.md: tree forces within ~1e-2 per component, whose
  //    work errors largely cancel over a run). Measured 2.35e-4 at these 1500 + 500
  //    particles. With u held at 0 (the floor before Tillotson's went to -E0 eta^2/2) the
  //    same case gave 4.3e-3, created at t = 70-130 s as 209 compressed basalt particles
  //    (rho 2780 > rho0, P 0.84 GPa) reached u = 0 and were held there while their cold
  //    pressure still did work: this bound catches that floor.
  test::StabilityBounds b;
  b.rho = {1.0, 23.5e3};
  b.u = {-1e5, 1e7};
  b.dt_floor = 1.0;
  b.energy_bound = 1e-3;
  b.snapshot_every = t_end / 4;
  b.t_end = t_end;
  const auto rec = test::check_run(scene.run.output_dir, b);

  // Tree and h: the particle cloud's extent at the end, and the largest h against it.
  double extent0 = 0, extent = 0, h_max = 0, h_max_first = 0, h_relation = 0;
  const auto files = test::snapshot_files(scene.run.output_dir);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const io::Snapshot s = io::read_snapshot(files[k]);
    const auto x = s.particles.vec(Field::position);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[c][i]);
        hi[c] = std::max(hi[c], x[c][i]);
      }
    const double e = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    double hm = 0;
    for (double h : s.particles.real(Field::smoothing_length)) hm = std::max(hm, h);
    if (k == 0) {
      extent0 = e;
      h_max_first = hm;
    }
    extent = e;
    h_max = std::max(h_max, hm);
    EXPECT_LT(hm, e) << files[k] << ": h beyond the whole particle cloud";
    const auto h = s.particles.real(Field::smoothing_length), m = s.particles.real(Field::mass);
    const auto rho = s.particles.real(Field::density);
    double worst = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      worst = std::max(worst, std::abs(h[i] / (1.487 * std::cbrt(m[i] / rho[i])) - 1));
    h_relation = std::max(h_relation, worst);
    EXPECT_LT(worst, 1e-4) << files[k] << ": h does not solve h = eta (m/rho)^(1/3)";
  }
  std::printf(
      "hit-and-run %zu particles (R_t %.0f km, R_i %.0f km, contact at %.0f s, t_end "
      "%.0f s): %ld steps, %.1f s wall; rho %.3g..%.3g, u %.3g..%.3g, dt_min %.3g s, "
      "energy error %.2e (summary %.2e); extent %.0f -> %.0f km; h_max %.0f km (start "
      "%.0f km, IC %.0f km); worst |h / eta (m/rho)^(1/3) - 1| %.1e\n",
      n, R_t / 1e3, R_i / 1e3, t_end - 4000.0, t_end, summary.steps, wall, rec.rho.lo, rec.rho.hi,
      rec.u.lo, rec.u.hi, rec.dt_min, rec.energy_error, summary.energy_drift, extent0 / 1e3,
      extent / 1e3, h_max / 1e3, h_max_first / 1e3, h0_max / 1e3, h_relation);
  // Debris flung far: the cloud has grown (the bodies separate after the graze).
  EXPECT_GT(extent, 1.5 * extent0);
  // h stays bounded: below half the final extent (measured far below; isolated particles
  // take h up to their distance from the nearest body, not beyond the domain).
  EXPECT_LT(h_max, 0.5 * extent);
}

}  // namespace
