// Noh (1987) implosion in 3D (VALIDATION.md): rho0 = 1, P0 = 1e-6, v = -r_hat, gamma 5/3.
// Exact: a shock at r = t/3 with post-shock density 64 behind it ((gamma+1)/(gamma-1))^3 and
// pre-shock density rho0 (1 + t/r)^2. SPH shows wall heating (a density dip) at the centre,
// so the post-shock density is measured as the peak of the shell-averaged profile.
// Set-up: FCC sphere of radius 1, open boundary (sph/icgen/test_problems.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.6;  // shock at r = 0.2
constexpr double kGamma = 5.0 / 3.0;

const char* kScene = R"([run]
t_end = 0.6
dimension = 3
checkpoint_every = 0
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.0
beta = 2.0
balsara = true
[materials.0]
gamma = 1.6666666666666667
)";

struct NohMeasured {
  double rho_peak, r_peak, rho_shell, pre_shock_error;
  double energy_drift;  ///< max over every step's row (stability_checks.hpp's energy_error)
  long steps;
  std::size_t particles;
  double shocked_mass = 0, shocked_mass_exact = 0;  ///< v_r > -1/2; initial r0 < 4t/3
  double shock_radius_from_mass = 0;                ///< (3 M_sh / 4 pi rho0)^(1/3) - t
  double p_post = 0, rho_post = 0, u_post = 0;      ///< means over 0.5 R_s < r < R_s - H_post
  double h_post = 0, h_pre = 0;                     ///< mean h behind / ahead of the shock
};

// Noh's exact solution at time t (rho0 = 1, |v| = 1, gamma 5/3): shock at R_s = t/3; behind it
// rho = 64, u = 1/2 (the inflow's kinetic energy, all thermalised), P = (gamma-1) 64 u = 21.33,
// v = 0; ahead, ballistic: rho = (1 + t/r)^2, v = -1. Mass: the gas inside the shock is the gas
// that started inside R_s + t = 4t/3 (the pre-shock flow is ballistic), M_sh = (4 pi/3)(4t/3)^3.
void measure_shock(const sph::io::Snapshot& ic, const sph::io::Snapshot& end, NohMeasured& m) {
  const auto& p = end.particles;
  const auto x = p.vec(sph::Field::position), v = p.vec(sph::Field::velocity);
  const auto mass = p.real(sph::Field::mass), rho = p.real(sph::Field::density);
  const auto u = p.real(sph::Field::internal_energy), h = p.real(sph::Field::smoothing_length);
  const auto x0 = ic.particles.vec(sph::Field::position);
  const auto m0 = ic.particles.real(sph::Field::mass);
  for (std::size_t i = 0; i < ic.particles.size(); ++i) {
    const double r0 = std::sqrt(x0.x[i] * x0.x[i] + x0.y[i] * x0.y[i] + x0.z[i] * x0.z[i]);
    if (r0 < 4 * kT / 3) m.shocked_mass_exact += m0[i];
  }
  std::vector<double> r(p.size()), vr(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    r[i] = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    vr[i] = r[i] > 0 ? (x.x[i] * v.x[i] + x.y[i] * v.y[i] + x.z[i] * v.z[i]) / r[i] : 0;
    if (vr[i] > -0.5) m.shocked_mass += mass[i];
  }
  m.shock_radius_from_mass = std::cbrt(3 * m.shocked_mass / (4 * M_PI)) - kT;
  const double Rs = kT / 3;
  double hp = 0, hq = 0;
  std::size_t np = 0, nq = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (r[i] < Rs) hp += h[i], ++np;
    if (r[i] > Rs && r[i] < 2 * Rs) hq += h[i], ++nq;
  }
  m.h_post = np ? hp / static_cast<double>(np) : 0;
  m.h_pre = nq ? hq / static_cast<double>(nq) : 0;
  double sp = 0, sr = 0, su = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (r[i] > 0.5 * Rs && r[i] < Rs) {
      sp += (kGamma - 1) * rho[i] * u[i];
      sr += rho[i];
      su += u[i];
      ++n;
    }
  if (n) {
    const double count = static_cast<double>(n);
    m.p_post = sp / count, m.rho_post = sr / count, m.u_post = su / count;
  }
  // Profiles for the record.
  const int bins = 16;
  std::vector<double> bp(bins), bu(bins), bv(bins);
  std::vector<int> bn(bins);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int b = static_cast<int>(r[i] / 0.4 * bins);
    if (b >= bins) continue;
    bp[b] += (kGamma - 1) * rho[i] * u[i];
    bu[b] += u[i];
    bv[b] += vr[i];
    ++bn[b];
  }
  for (int b = 0; b < bins; ++b)
    if (bn[b])
      std::printf("  r %.3f  <P> %7.3f  <u> %6.3f  <v_r> %+6.3f  (%d)\n", (b + 0.5) * 0.4 / bins,
                  bp[b] / bn[b], bu[b] / bn[b], bv[b] / bn[b], bn[b]);
  std::printf(
      "shocked mass %.4f (exact: started inside 4t/3: %.4f, %+.2f%%), R_s from it %.4f "
      "(exact %.4f); h behind %.4f, ahead %.4f; in 0.5 R_s < r < R_s: <P> %.3f (21.33) "
      "<rho> %.2f (64) <u> %.3f (0.5)\n",
      m.shocked_mass, m.shocked_mass_exact, 100 * (m.shocked_mass / m.shocked_mass_exact - 1),
      m.shock_radius_from_mass, Rs, m.h_post, m.h_pre, m.p_post, m.rho_post, m.u_post);
}

NohMeasured run_noh(std::size_t n_side) {
  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "noh.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::icgen::NohSpec spec;
  spec.n_side = n_side;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  const sph::io::Snapshot ic = sph::icgen::make_noh(spec);
  const auto summary = sph::integrator::run_scene(scene, ic, opt);
  const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
  EXPECT_NEAR(end.header.time, kT, 1e-12);
  const auto& p = end.particles;
  const auto x = p.vec(sph::Field::position);
  const auto rho = p.real(sph::Field::density);
  const auto u = p.real(sph::Field::internal_energy);
  // No NaN anywhere (the run itself stops loudly on one; this checks the written state).
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(std::isfinite(rho[i]) && std::isfinite(u[i]) && std::isfinite(x.x[i]) &&
                std::isfinite(x.y[i]) && std::isfinite(x.z[i]))
        << "particle " << i;
  }
  const double centre[3] = {0, 0, 0};
  const auto bins = sph::icgen::radial_density(end, centre, 0.4, 20);
  NohMeasured m{0,       0, 0, 0, sph::test::run_energy_error(scene.run.output_dir), summary.steps,
                p.size()};
  measure_shock(ic, end, m);
  double pre_sum = 0;
  int pre_n = 0;
  for (const auto& b : bins) {
    std::printf("  r %.3f  <rho> %7.3f  (%zu)\n", b.r, b.rho, b.count);
    if (b.rho > m.rho_peak) {
      m.rho_peak = b.rho;
      m.r_peak = b.r;
    }
    // Pre-shock gas, ballistic: rho0 (1 + t/r)^2, in 0.34 < r < 0.38 (ahead of the smeared
    // shock, and inside r = 1 - t = 0.4 where gas from the sphere's edge arrives; the
    // edge's density deficit, over ~h0, reaches into this window at low resolution).
    if (b.r > 0.34 && b.r < 0.38) {
      pre_sum += std::abs(b.rho / std::pow(1 + kT / b.r, 2) - 1);
      ++pre_n;
    }
  }
  m.pre_shock_error = pre_n > 0 ? pre_sum / pre_n : 1;
  // The post-shock shell 0.1 < r < 0.2 (behind the shock at t/3 = 0.2).
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    if (r > 0.1 && r < 0.2) {
      sum += rho[i];
      ++n;
    }
  }
  m.rho_shell = n > 0 ? sum / static_cast<double>(n) : 0;
  std::printf(
      "Noh 3D, %zu cells across, %zu particles, %ld steps: peak shell <rho> = %.2f at "
      "r = %.3f (exact 64 behind r = 0.2: error %.0f%%), <rho> in 0.1 < r < 0.2 = %.2f, "
      "pre-shock error %.1f%%, energy error (max over steps) %.2e\n",
      n_side, m.particles, m.steps, m.rho_peak, m.r_peak, 100 * (m.rho_peak / 64 - 1), m.rho_shell,
      100 * m.pre_shock_error, m.energy_drift);
  return m;
}

}  // namespace

#ifndef SPH_NOH_LONG
// 16 FCC cells across the sphere (8.6k particles). The exact solution is checked through
// quantities that stay meaningful at this resolution, each with its error budget:
//  - Shock position from the shocked mass (particles with v_r > -1/2, i.e. decelerated by
//    more than half): R_m = (3 M_sh / 4 pi rho0)^(1/3) - t against t/3. A mass count does not
//    depend on where inside the shock the mass sits, so the wall-heated core (low density,
//    excess entropy at the centre: Noh 1987, J. Comput. Phys. 72, 78; in SPH Price 2008, J.
//    Comput. Phys. 227, 10040, sec. 5) moves R_m only through the extra volume it takes, and
//    the smeared shock front only by how far its mid-velocity point sits from the exact jump.
//    Both are resolution errors: the SPH shock is a few h wide and the wall-heated region a few
//    h across, and the viscosity also decelerates the converging inflow ahead of the shock
//    (it acts on any v.r < 0; measured v_r = -0.85 at r = 0.39). Bound: t/3 - H/4 <= R_m <=
//    t/3 + 1.5 H, H = gamma_K h of the pre-shock gas (t/3 < r < 2t/3). Measured (16, 24, 32
//    cells, tests/long/hydro_noh_convergence.cpp): R_m - t/3 = 1.26, 1.08, 0.98 H, so the
//    error converges with h (orders 1.4 and 1.3) and the bound does not widen with N. Too
//    weak a pressure force lets the inflow run on (R_m below t/3), too strong a heating
//    puffs the shocked gas up (R_m beyond).
//  - Total energy to 1e-3 at every step (issue 3, as Sedov and Sod): the mass-weighted
//    kinetic energy of the inflow must all reappear as heat; a heating or pressure term out of
//    balance with the force shows here.
//  - Pre-shock density rho0 (1 + t/r)^2 within 25% in 0.34 < r < 0.38 (ballistic gas; the
//    window and the bound as before: the edge's density deficit reaches into it at this h),
//    and nothing above 64 + 10% (a density above the exact post-shock value would be an
//    overshoot no SPH solution of this problem shows).
// The post-shock density itself (exact 64) is 20.1 here, 31.7 at 24 and 39.9 at 32 cells:
// its convergence is asserted in the long test, not a value here.
TEST(HydroNoh, ShockPositionFromShockedMassAndEnergy) {
  const NohMeasured m = run_noh(16);
  const double H = 1.825742 * m.h_pre;  // cubic spline gamma_K (VALIDATION.md)
  std::printf("R_m - t/3 = %.4f = %.2f H (H = %.4f); bounds -0.25 H .. 1.5 H\n",
              m.shock_radius_from_mass - kT / 3, (m.shock_radius_from_mass - kT / 3) / H, H);
  EXPECT_GT(m.shock_radius_from_mass, kT / 3 - 0.25 * H);
  EXPECT_LT(m.shock_radius_from_mass, kT / 3 + 1.5 * H);
  EXPECT_LT(m.energy_drift, 1e-3);
  EXPECT_LT(m.rho_peak, 1.1 * 64);
  EXPECT_LT(m.pre_shock_error, 0.25);
}
#endif
