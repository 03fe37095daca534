#pragma once
// The static-planet check shared by tests/validation/static_planet.cpp (2 t_dyn) and
// tests/long/static_planet_10tdyn.cpp (10 t_dyn): place and relax a two-layer Mars-mass body
// (iron core 30%, granite mantle) with the given [hydro] density_estimate, evolve it without
// damping for `duration` dynamical times with the same estimate and assert the criteria stated
// in those files (RMS speed < 1% v_esc, r90 within 1%, no layer mixing beyond one core particle
// spacing). Before evolving, the relaxed body is compared with its hydrostatic profile
// (check_against_profile below), not only with itself later: a body relaxed with a wrong
// pressure force or a wrong G finds a different equilibrium, which it would then keep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "sph/eos/materials.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/profile_options.hpp"
#include "sph/icgen/relax.hpp"
#include "sph/icgen/relax_static.hpp"
#include "support/mars_profile.hpp"

namespace sph::test {

/// The radius enclosing `fraction` of the mass about the centre of mass, each particle's mass
/// spread uniformly over [r_i - s_i/2, r_i + s_i/2], s_i = (m_i / rho_profile(r_i))^(1/3) its
/// spacing: SEA puts particles on shells about one spacing apart, so the plain quantile of
/// the particle radii (icgen::radius_containing) jumps by a shell (~10% of R at 2000
/// particles); spread over their shells, the particles' cumulative mass follows the profile's.
inline double spread_radius_containing(const Particles& p, const icgen::Profile& profile,
                                       double fraction) {
  const auto x = p.vec(Field::position);
  const auto m = p.real(Field::mass);
  double c[3] = {0, 0, 0}, mt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mt += m[i];
    for (int k = 0; k < 3; ++k) c[k] += m[i] * x[k][i];
  }
  for (double& ck : c) ck /= mt;
  // Piecewise-linear cumulative mass: +m/s slope from r - s/2, -m/s from r + s/2.
  std::vector<std::pair<double, double>> kinks;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(std::pow(x.x[i] - c[0], 2) + std::pow(x.y[i] - c[1], 2) +
                               std::pow(x.z[i] - c[2], 2));
    const double s = std::cbrt(m[i] / profile.at(r).rho);
    kinks.push_back({r - s / 2, m[i] / s});
    kinks.push_back({r + s / 2, -m[i] / s});
  }
  std::sort(kinks.begin(), kinks.end());
  double acc = 0, slope = 0, r_prev = kinks.front().first;
  const double target = fraction * mt;
  for (const auto& [r, ds] : kinks) {
    const double next = acc + slope * (r - r_prev);
    if (next >= target && slope > 0) return r_prev + (target - acc) / slope;
    acc = next;
    slope += ds;
    r_prev = r;
  }
  return r_prev;
}

/// What a 10% error in G (or in the pressure force) would do to the profile: hydrostatic
/// pressure scales with G at fixed density, so each layer is compressed by
/// eps(r) = 0.1 P / (rho c^2) (c the Tillotson sound speed there, drho/rho = dP / (rho c^2)).
/// Central density: eps(0). The radius enclosing a Lagrangian mass: delta(r^3) = -int 3 r^2 eps
/// dr, so delta r90 / r90 = -int_0^r90 r^2 eps dr / r90^3.
struct ProfileSensitivity {
  double central_density = 0, r90 = 0;
};
inline ProfileSensitivity ten_percent_g_sensitivity(const icgen::Profile& p, double r90) {
  const eos::Materials mats = eos::Materials::with_builtins();
  auto eps = [&](const icgen::ProfilePoint& q) {
    const double c = mats.state(q.material_id, q.rho, q.u).c;
    return 0.1 * q.P / (q.rho * c * c);
  };
  ProfileSensitivity s;
  s.central_density = eps(p.points.front());
  double integral = 0;
  for (std::size_t k = 1; k < p.points.size(); ++k) {
    const auto &a = p.points[k - 1], &b = p.points[k];
    if (a.r >= r90) break;
    const double rb = std::min(b.r, r90);
    integral += 0.5 * (a.r * a.r * eps(a) + rb * rb * eps(b)) * (rb - a.r);
  }
  s.r90 = integral / (r90 * r90 * r90);
  return s;
}

/// The relaxed body against its hydrostatic profile, asserted for the interface estimate (what
/// `icgen body --relax` makes; `asserted` false: printed only). Tolerances:
///  - central density (mean SPH density of the innermost SEA shell against the profile's mean
///    there, relax.hpp's shell error) and every interior shell (more than H from the surface
///    and the layer boundaries): 1%, the relax criterion (issue 6 note; VALIDATION.md's
///    static-planet criterion, Kegerreis et al. 2019). A 10% error in G or in the pressure
///    force moves the centre by ~1.6% for this body (ten_percent_g_sensitivity), so the 1%
///    can see it; the test requires that margin (sensitivity above the tolerance).
///  - r90 (spread_radius_containing) against the profile's radius enclosing 0.9 M: printed
///    with the shift that 1% everywhere inside r90 plus the known free-surface compaction
///    (+3.4% in the shell below the surface, ARCHITECTURE.md "Known limits") over the outer
///    support H would give, int_0^r90 r^2 (0.01 + 0.034 [r > R - H]) dr / r90^3, and with what
///    a 10% G error would do. Not asserted: at 2000 particles the body is so stiff that 10% in
///    G moves r90 by 0.5%, below that allowance (1.2%), and the outermost shell, which holds
///    a tenth of the mass, sinks at the free surface (measured r90 -3.5% standard, -3.8%
///    interface; placed body +0.1%): r90 cannot tell a wrong G from the known surface error.
/// The standard estimate is printed, not asserted: it smooths the core-mantle jump (ARCHITECTURE.md
/// "Known limits"), and its relaxed core sits 1.4-1.5% above the profile (no interior shell
/// within 1%), the known limit that the interface estimate removes.
inline void check_against_profile(const Particles& body, const icgen::Profile& p,
                                  const icgen::RelaxReport& rr, double H, bool asserted) {
  const double r90_profile = p.radius_enclosing(0.9 * p.mass);
  const double r90 = spread_radius_containing(body, p, 0.9);
  const double r_outer = std::max(p.radius - H, 0.0);
  double allowance = 0;
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) {
    const double r = (k + 0.5) * r90_profile / steps;
    allowance += r * r * (0.01 + (r > r_outer ? 0.034 : 0.0)) * r90_profile / steps;
  }
  const double r90_tolerance = allowance / std::pow(r90_profile, 3);
  const ProfileSensitivity g = ten_percent_g_sensitivity(p, r90_profile);
  const double central = rr.after.error.empty() ? 1.0 : rr.after.error.front();
  std::printf(
      "relaxed against the profile: r90 %.1f km (profile %.1f km): %+.3f%% (allowance "
      "%.3f%%, not asserted; a 10%% G error: %.3f%%); innermost shell (r %.0f km) density %+.3f%% "
      "(tolerance 1%%; a 10%% G error: %.3f%%)\n",
      r90 / 1e3, r90_profile / 1e3, 100 * (r90 / r90_profile - 1), 100 * r90_tolerance, 100 * g.r90,
      rr.after.radius.empty() ? 0.0 : rr.after.radius.front() / 1e3, 100 * central,
      100 * g.central_density);
  std::printf("interior shells within 1%%: %zu/%zu\n", rr.after.interior_within,
              rr.after.interior_checked);
  if (!asserted) return;
  EXPECT_LT(0.01, g.central_density) << "the central check could not see a 10% error in G";
  EXPECT_LT(std::abs(central), 0.01) << "relaxed centre off its hydrostatic profile";
  EXPECT_GE(rr.after.interior_checked, 1u);
  EXPECT_EQ(rr.after.interior_within, rr.after.interior_checked)
      << "an interior shell of the relaxed body is more than 1% off its profile";
}

inline void run_static_planet(std::size_t particles, double relax_time, double duration,
                              scene::DensityEstimate estimate, bool time_bins = false) {
  using namespace sph::icgen;
  const Profile& p = sph::test::mars_profile();
  const BodyLayout layout = plan_body_shells(p, particles);
  BodyOptions bo;
  bo.particles = particles;
  Particles body = place_body(p, layout, bo);
  RelaxOptions ro;
  ro.progress = false;
  ro.relax_time = relax_time;
  ro.density_estimate = estimate;
  std::printf("density estimate: %s\n", scene::density_estimate_name(estimate));
  const double r90_placed = spread_radius_containing(body, p, 0.9);
  const RelaxReport rr = relax_body(body, p, layout, ro);
  std::printf("placed body: r90 (spread over shells) %.1f km, profile %.1f km (%+.3f%%)\n",
              r90_placed / 1e3, p.radius_enclosing(0.9 * p.mass) / 1e3,
              100 * (r90_placed / p.radius_enclosing(0.9 * p.mass) - 1));
  std::printf("%s", format_relax_report(rr, ro).c_str());
  {
    // The support H near the surface: the mean h of the outermost SEA shell's particles
    // (relax_body leaves the centre of mass at the origin), Wendland C2's gamma_K (the kernel
    // relax_body and evolve_static use).
    const auto h = body.real(Field::smoothing_length);
    const auto x = body.vec(Field::position);
    const double r_last = layout.shells.back().r_inner;
    double h_sum = 0;
    std::size_t n_out = 0;
    for (std::size_t i = 0; i < body.size(); ++i)
      if (std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]) > r_last) {
        h_sum += h[i];
        ++n_out;
      }
    ASSERT_GT(n_out, 0u);
    check_against_profile(body, p, rr, 1.936492 * h_sum / static_cast<double>(n_out),
                          estimate == scene::DensityEstimate::interface);
  }

  StaticOptions so;
  so.duration = duration;
  so.density_estimate = estimate;
  so.time_bins = time_bins;
  const StaticReport sr = evolve_static(body, p, so);
  const double s_core = std::cbrt(layout.layer_particle_mass[0] / p.at(p.layer_radii[0], 0).rho);
  std::printf(
      "static: %.3g t_dyn (t_dyn %.4g s), %ld steps, %.1f s wall; r_cmb %.1f km, core "
      "spacing %.1f km\n",
      duration, sr.t_dyn, sr.steps, sr.wall_seconds, sr.boundary_radius / 1e3, s_core / 1e3);
  for (const StaticSample& s : sr.samples)
    std::printf(
        "  t = %5.2f t_dyn: rms/v_esc %.3e  r90/r90_0 - 1 %+.3e  iron beyond r_cmb "
        "%+.1f km  granite inside r_cmb %+.1f km\n",
        s.time, s.rms_over_vesc, s.r90_ratio - 1, s.inner_beyond / 1e3, s.outer_inside / 1e3);
  std::printf(
      "max rms/v_esc %.3e, max |r90 ratio - 1| %.3e, iron beyond %.2f s, granite inside "
      "%.2f s\n",
      sr.max_rms_over_vesc, sr.max_r90_deviation, sr.max_inner_beyond / s_core,
      sr.max_outer_inside / s_core);
  EXPECT_LT(sr.max_rms_over_vesc, 0.01);
  EXPECT_LT(sr.max_r90_deviation, 0.01);
  EXPECT_LT(sr.max_inner_beyond, s_core);
  EXPECT_LT(sr.max_outer_inside, s_core);
}

}  // namespace sph::test
