// A Tillotson granite sphere at rest under self-gravity does not blow up (issue 5: "A Tillotson
// granite sphere at rest under self-gravity does not blow up in the first sound crossing times
// (pressure floor and cut-off behave)").
//
// Body: radius 1000 km, granite (material 101, Melosh 1989 via VALIDATION.md), isothermal
// 300 K, 1 bar at the surface: solve_profile + place_body (SEA shells, Kegerreis et al. 2019),
// 3000 particles, unrelaxed. Central pressure 0.94 GPa. At 300 K Tillotson's thermal pressure
// at rho0 is ~1 GPa, so the profile runs from 0.937 rho0 at the surface (expanded, cold side)
// to 0.990 rho0 at the centre: the outer layers sit in the expanded state where the pressure
// floor and cut-off act.
// Run: Wendland C2 (eta 1.487), SWIFT's planetary viscosity (alpha 1.5, beta 4; VALIDATION.md),
// tree gravity theta 0.5 with kernel softening, no damping, for two sound-crossing times
// t_sc = int_{-R}^{R} dr / c(r) over the profile's diameter (744 s).
// The unrelaxed free surface (SPH density ~10-35% low within H of it, icgen_body_density.cpp)
// makes the outer shells settle and the body ring. A blow-up would show as non-finite values,
// densities far outside the solid's range, speeds approaching escape or particles flung off.
// Bounds:
//  - every value finite in every snapshot (every t_sc / 16);
//  - 0.5 rho0 <= rho <= 2 rho0 (rho0 = 2680 kg/m^3; only a runaway leaves this range);
//  - RMS speed below 5% of the escape speed sqrt(2 G M / R) = 1198 m/s: settling of an
//    unrelaxed body moves particles by a fraction of the spacing per sound-crossing time,
//    ~(spacing / R) c ~ 0.05 c ~ 0.1 v_esc at most, and ringing from the surface deficit is of the
//    same order (the static-
//    planet criterion of VALIDATION.md, 1% of v_esc, is for relaxed bodies);
//  - no particle beyond 1.1 R from the centre of mass (the outermost shell sits at ~0.95 R;
//    1.1 R is half a kernel support H ~ 0.3 R further out).
//  - pressure: P >= 0 everywhere, and P = 0 for some particles in every snapshot (the floor
//    acts: the expanded surface layers have a negative Tillotson pressure, A (rho/rho0 - 1)
//    ~ -1e9 Pa against a thermal part ~ +2e8 Pa at 300 K);
//  - the interior (r < R/2) mass-weighted mean pressure over the profile's at the same radii,
//    averaged over the snapshots from t_sc/2 on (every t_sc/16), within 7% of 1: the body is
//    in hydrostatic balance on average. It rings about that balance (the unrelaxed surface
//    starts it, and the interior pressure is stiff: 1% in density is 18% of P_c here), with
//    amplitude 0.29 and a period of ~1.1 t_sc; a mean over 1.36 periods of a sinusoid of
//    amplitude A is off by at most A sin(0.36 pi) / (1.36 pi) = 0.21 A = 0.061. A 10% error
//    in G or in the pressure force shifts the balance itself by 10%;
//  - total energy within 1e-3 of its scale at every step (issue 3's level for the global
//    step; tree gravity at opening angle 0.5 holds ~1e-3 in the validation gravity runs).
// Measured: rho/rho0 0.657..1.002, RMS speed at most 1.83e-2 v_esc (t = 0.25 t_sc, then
// ringing down to ~0.6e-2), r_max 0.947 R, interior pressure ratio 0.74..1.32 with mean
// 1.0001, energy error 2.4e-5 (max over steps).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "sph/core/constants.hpp"
#include "sph/eos/materials.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/profile_options.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

TEST(GraniteSphere, StaysBoundedForTwoSoundCrossings) {
  icgen::ProfileOptions po;
  po.radius = 1000.0;
  po.radius_unit = "km";
  po.layers = {"granite"};
  const icgen::Profile profile = icgen::solve_profile(po.spec());
  const double R = profile.radius, M = profile.mass, rho0 = 2680.0;
  const double v_esc = std::sqrt(2 * constants::G * M / R);

  // Sound-crossing time over the diameter from the profile's sound speeds.
  const eos::Materials mats = eos::Materials::with_builtins();
  double t_half = 0;
  for (std::size_t k = 1; k < profile.points.size(); ++k) {
    const auto& a = profile.points[k - 1];
    const auto& b = profile.points[k];
    const double ca = mats.state(101, a.rho, a.u).c, cb = mats.state(101, b.rho, b.u).c;
    t_half += (b.r - a.r) * 0.5 * (1 / ca + 1 / cb);
  }
  const double t_sc = 2 * t_half;

  icgen::BodyOptions bo;
  bo.particles = 3000;
  io::Snapshot ic;
  ic.particles = icgen::place_body(profile, bo);
  const std::size_t n = ic.particles.size();

  test::TempDir dir;
  std::ostringstream text;
  text.precision(17);
  text << "[run]\nt_end = " << 2 * t_sc << "\nsnapshot_every = " << t_sc / 16
       << "\ncheckpoint_every = 0\n"
       << "[hydro]\nkernel = \"wendland_c2\"\neta = 1.487\ncfl = 0.2\n"
       << "[artificial_viscosity]\nalpha = 1.5\nbeta = 4.0\nbalsara = true\n"
       << "[self_gravity]\nmode = \"tree\"\nopening_angle = 0.5\nsoftening = \"kernel\"\n";
  scene::Scene scene = scene::parse_scene(text.str(), "granite.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = integrator::run_scene(scene, std::move(ic), opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const double energy = test::run_energy_error(scene.run.output_dir);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(scene.run.output_dir))
    if (e.path().filename().string().rfind("snapshot_", 0) == 0) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 33u);
  double worst_rms = 0, worst_r = 0, rho_lo = 1e300, rho_hi = 0, P_ratio_sum = 0;
  int P_ratio_n = 0;
  for (const auto& f : files) {
    const io::Snapshot s = io::read_snapshot(f);
    const auto& p = s.particles;
    ASSERT_EQ(p.size(), n);
    for (Field fl : p.fields()) {
      // Real, vector and tensor components (integers and pools have none).
      for (int c = 0; c < component_count(info(fl).kind); ++c)
        for (double x : p.component(fl, c))
          ASSERT_TRUE(std::isfinite(x)) << f << ": " << info(fl).name;
    }
    const auto x = p.vec(Field::position), v = p.vec(Field::velocity);
    const auto m = p.real(Field::mass), rho = p.real(Field::density);
    double mv2 = 0, mt = 0, cx = 0, cy = 0, cz = 0, lo = 1e300, hi = 0;
    for (std::size_t i = 0; i < n; ++i) {
      mt += m[i];
      cx += m[i] * x.x[i];
      cy += m[i] * x.y[i];
      cz += m[i] * x.z[i];
      mv2 += m[i] * (v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i]);
      lo = std::min(lo, rho[i]);
      hi = std::max(hi, rho[i]);
    }
    cx /= mt;
    cy /= mt;
    cz /= mt;
    double r_max = 0;
    for (std::size_t i = 0; i < n; ++i)
      r_max = std::max(r_max, std::sqrt(std::pow(x.x[i] - cx, 2) + std::pow(x.y[i] - cy, 2) +
                                        std::pow(x.z[i] - cz, 2)));
    // Pressure: Tillotson's floor (P_min = 0, no tension: ARCHITECTURE.md) holds everywhere
    // and acts (the expanded cold surface layers, rho/rho0 0.66-0.94, have a negative
    // Tillotson pressure), and the interior's mass-weighted mean pressure (r < R/2) against the
    // profile's at the same radii.
    const auto P = p.real(Field::pressure);
    double P_in = 0, P_prof = 0, P_lo = 1e300;
    std::size_t floored = 0;
    for (std::size_t i = 0; i < n; ++i) {
      P_lo = std::min(P_lo, P[i]);
      floored += P[i] == 0.0;
      const double r =
          std::sqrt(std::pow(x.x[i] - cx, 2) + std::pow(x.y[i] - cy, 2) + std::pow(x.z[i] - cz, 2));
      if (r < R / 2) {
        P_in += m[i] * P[i];
        P_prof += m[i] * profile.at(r).P;
      }
    }
    EXPECT_GE(P_lo, 0.0) << f << ": pressure below Tillotson's floor P_min = 0";
    EXPECT_GT(floored, 0u) << f << ": no particle at the floor (the surface layers should be)";
    const double P_ratio = P_in / P_prof;
    if (s.header.time >= 0.5 * t_sc) {
      P_ratio_sum += P_ratio;
      ++P_ratio_n;
    }
    const double rms = std::sqrt(mv2 / mt);
    std::printf(
        "t = %7.1f s (%.2f t_sc): rho/rho0 %.3f..%.3f, RMS speed %.2f m/s (%.2e v_esc), "
        "r_max %.4f R; P >= %.3g Pa (%zu at the floor), <P>(r < R/2) / profile %.4f\n",
        s.header.time, s.header.time / t_sc, lo / rho0, hi / rho0, rms, rms / v_esc, r_max / R,
        P_lo, floored, P_ratio);
    worst_rms = std::max(worst_rms, rms);
    worst_r = std::max(worst_r, r_max);
    rho_lo = std::min(rho_lo, lo);
    rho_hi = std::max(rho_hi, hi);
  }
  std::printf("granite sphere: profile rho/rho0 %.4f (centre) .. %.4f (surface), P_c = %.3e Pa\n",
              profile.rho_center / rho0, profile.points.back().rho / rho0, profile.P_center);
  std::printf(
      "granite sphere: %zu particles, R = %.0f km, M = %.3e kg, t_sc = %.1f s, "
      "v_esc = %.0f m/s; %ld steps in %.1f s wall; worst: rho/rho0 %.3f..%.3f, RMS "
      "%.2e v_esc, r_max %.4f R; energy error (max over steps) %.2e\n",
      n, R / 1e3, M, t_sc, v_esc, summary.steps, wall, rho_lo / rho0, rho_hi / rho0,
      worst_rms / v_esc, worst_r / R, energy);
  std::printf("granite sphere: interior <P> / profile averaged over t >= t_sc/2: %.4f\n",
              P_ratio_sum / P_ratio_n);
  EXPECT_NEAR(P_ratio_sum / P_ratio_n, 1.0, 0.07);
  EXPECT_LT(energy, 1e-3);
  EXPECT_GE(rho_lo, 0.5 * rho0);
  EXPECT_LE(rho_hi, 2.0 * rho0);
  EXPECT_LT(worst_rms, 0.05 * v_esc);
  EXPECT_LT(worst_r, 1.1 * R);
}

}  // namespace
