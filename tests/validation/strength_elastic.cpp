// [strength] against elastic-wave theory and conservation (issue 21): Benz & Asphaug (1999)
// basalt (Tillotson A = 26.7 GPa, rho0 = 2700 kg/m^3, G = 22.7 GPa): bulk sound speed
// c = sqrt(A/rho0) = 3.145 km/s, longitudinal c_L = sqrt(c^2 + 4G/(3 rho0)) = 4.593 km/s,
// shear c_S = sqrt(G/rho0) = 2.900 km/s. Amplitudes are kept small (stress ~1e-3 of the yield
// strength), so the response is linear elastic and the analytic speeds hold.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/icgen/lattice.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/basalt_body.hpp"
#include "support/bitwise.hpp"
#include "support/reproducible_run.hpp"
#include "support/temp_dir.hpp"

namespace {

using sph::Field;
using Points = std::vector<std::array<double, 3>>;

constexpr double kRho0 = 2700, kA = 2.67e10, kG = 2.27e10;
const double kC = std::sqrt(kA / kRho0);
const double kCL = std::sqrt(kC * kC + 4 * kG / (3 * kRho0));
const double kCS = std::sqrt(kG / kRho0);

using sph::test::basalt_body;

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::vector<sph::io::Snapshot> run(const std::string& scene_text, const sph::io::Snapshot& ic) {
  const sph::scene::Scene scene = sph::scene::parse_scene(scene_text, "strength.toml", ".");
  std::vector<sph::io::Snapshot> out;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  opt.write_files = false;
  opt.on_output = [&](const sph::io::Snapshot& s) { out.push_back(s); };
  sph::integrator::run_scene(scene, ic, opt);
  return out;
}

// ---- a longitudinal pulse in 1D -----------------------------------------------------------
TEST(StrengthElastic, LongitudinalPulseTravelsAtTheLongitudinalSoundSpeed) {
  // A 1 m periodic rod of 1000 particles, a Gaussian velocity pulse of 1 m/s (stress
  // rho c_L v = 12 MPa, 3e-3 of Y) and width 20 spacings: it splits into two halves that run
  // at +-c_L. In 1D the strain is uniaxial, so the speed is c_L (4.59 km/s), not the bulk c
  // (3.15 km/s): the shear modulus acts through S_xx = (4/3) G eps_xx. eta = 2 (6.5
  // neighbours in 1D with Wendland C2): at eta = 1.2 (3.9 neighbours) the hydro alone, G = 0,
  // runs the pulse at 3252 m/s, +3.4% on the bulk c; at eta = 2 at 3133.5 m/s (-0.36%), and
  // with strength at 4597.0 m/s (+0.08%; -0.45% with plain kernel gradients).
  const std::size_t n = 1000;
  const double L = 1.0, dx = L / n, width = 20 * dx, x0 = 0.3, t_end = 0.3 / kCL;
  const sph::icgen::LatticeSpec ls{{0, 0, 0}, {n, 0, 0}, dx};
  sph::io::Snapshot ic = basalt_body(sph::icgen::cubic_lattice(ls), n / L, 2.0, 1);
  ic.header.periodic = true;
  ic.header.box_size = {L, 0, 0};
  auto v = ic.particles.vec(Field::velocity);
  const auto x = std::as_const(ic.particles).vec(Field::position);
  for (std::size_t i = 0; i < n; ++i) v.x[i] = std::exp(-std::pow((x.x[i] - x0) / width, 2));
  const std::string scene = "[run]\nt_end = " + num(t_end) +
                            "\ndimension = 1\ncheckpoint_every = 0\n[box]\nperiodic = [1.0, 0, 0]\n"
                            "[hydro]\nkernel = \"wendland_c2\"\neta = 2.0\n[strength]\n";
  const auto out = run(scene, ic);
  const sph::io::Snapshot& end = out.back();
  ASSERT_NEAR(end.header.time, t_end, 1e-12 * t_end);
  // The right-going half's peak (x > x0), located by a parabola through the largest
  // sample and its two neighbours (particles are Morton-sorted: sort by x first).
  const auto& p = end.particles;
  std::vector<std::pair<double, double>> xv;
  for (std::size_t i = 0; i < p.size(); ++i)
    xv.emplace_back(p.vec(Field::position).x[i], p.vec(Field::velocity).x[i]);
  std::sort(xv.begin(), xv.end());
  std::size_t k = 1;
  for (std::size_t i = 1; i + 1 < xv.size(); ++i)
    if (xv[i].first > x0 && xv[i].second > xv[k].second) k = i;
  const double y0 = xv[k - 1].second, y1 = xv[k].second, y2 = xv[k + 1].second;
  const double peak = xv[k].first + 0.5 * dx * (y0 - y2) / (y0 - 2 * y1 + y2);
  const double speed = (peak - x0) / t_end;
  std::printf(
      "1D basalt pulse: peak at %.5f m after %.4g s: %.1f m/s (c_L %.1f, c %.1f); "
      "amplitude %.3f (exact 0.5)\n",
      peak, t_end, speed, kCL, kC, y1);
  // Within 2% of c_L (the bound; measured +0.08%), which rules out the bulk speed
  // (-31%) and a stress force off by 10% in its modulus (-3.5% in speed).
  EXPECT_NEAR(speed, kCL, 0.02 * kCL);
  // Linear theory splits the pulse into two halves of amplitude 1/2.
  EXPECT_NEAR(y1, 0.5, 0.05);
}

// ---- a standing shear wave in 2D ----------------------------------------------------------
// v_y = A sin(k x), k = 2 pi / (1 m), in a periodic 1 m x 0.125 m box of 64 x 8 basalt
// particles (eta 1.5), and the scene's head: [run] to t_end with outputs every `every`,
// [box], [hydro] and [strength] (the caller appends its keys).
struct ShearWave {
  sph::io::Snapshot ic;
  std::string scene;
  double k = 2 * M_PI, period = 2 * M_PI / (kCS * 2 * M_PI);
};
ShearWave shear_wave(double A, double t_end_periods, double every_periods) {
  const std::size_t nx = 64, ny = 8;
  const double L = 1.0, dx = L / nx;
  ShearWave w;
  const sph::icgen::LatticeSpec ls{{0, 0, 0}, {nx, ny, 0}, dx};
  w.ic = basalt_body(sph::icgen::cubic_lattice(ls), 1 / (dx * dx), 1.5, 2);
  w.ic.header.periodic = true;
  w.ic.header.box_size = {L, ny * dx, 0};
  auto v = w.ic.particles.vec(Field::velocity);
  const auto x = std::as_const(w.ic.particles).vec(Field::position);
  for (std::size_t i = 0; i < w.ic.particles.size(); ++i) v.y[i] = A * std::sin(w.k * x.x[i]);
  w.scene = "[run]\nt_end = " + num(t_end_periods * w.period) +
            "\nsnapshot_every = " + num(every_periods * w.period) +
            "\ndimension = 2\ncheckpoint_every = 0\n[box]\nperiodic = [1.0, " + num(ny * dx) +
            ", 0]\n[hydro]\nkernel = \"wendland_c2\"\neta = 1.5\n[strength]\n";
  return w;
}

TEST(StrengthElastic, StandingShearWaveOscillatesAtShearSpeedTimesWavenumber) {
  // v_y = A sin(k x) in a periodic 1 m x 0.125 m box of 64 x 8 particles: a standing shear
  // wave, v_y(x, t) = A sin(k x) cos(omega t) with omega = c_S k (the bulk modulus plays no
  // part: the motion is transverse, div v = 0). Its projection a(t) = sum v_y sin(kx) /
  // sum sin^2(kx) crosses zero at T/4 and 3T/4; their distance is half the period.
  const double A = 0.1;
  const ShearWave w = shear_wave(A, 1.1, 1.0 / 80);
  const double k = w.k, period = w.period;
  const auto out = run(w.scene, w.ic);
  std::vector<double> t, amp;
  for (const auto& s : out) {
    const auto& p = s.particles;
    double num = 0, den = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double weight = std::sin(k * p.vec(Field::position).x[i]);
      num += p.vec(Field::velocity).y[i] * weight;
      den += weight * weight;
    }
    t.push_back(s.header.time);
    amp.push_back(num / den);
  }
  std::vector<double> zeros;
  for (std::size_t i = 1; i < t.size(); ++i)
    if ((amp[i - 1] > 0) != (amp[i] > 0))
      zeros.push_back(t[i - 1] + (t[i] - t[i - 1]) * amp[i - 1] / (amp[i - 1] - amp[i]));
  ASSERT_GE(zeros.size(), 2u);
  const double measured = 2 * (zeros[1] - zeros[0]);
  double trough = 0;
  for (double a : amp) trough = std::min(trough, a);
  std::printf("2D basalt shear wave: period %.5g s (c_S k: %.5g s), trough %.4f (exact %.4f)\n",
              measured, period, trough, -A);
  // omega = c_S k within 2% (the bound; zero crossings interpolated between outputs
  // 1/80 of a period apart, an error ~1e-4 T). Measured: the period -0.12% at eta = 1.5 with
  // the corrected kernel gradients (+0.56% with plain ones, +1.5% at eta = 1.2: SPH's
  // dispersion at 64 particles per wavelength).
  EXPECT_NEAR(measured, period, 0.02 * period);
  // The trough at T/2 is -A: no numerical damping without artificial viscosity beyond 2%.
  EXPECT_NEAR(trough, -A, 0.02 * A);
}

}  // namespace

namespace {

// A basalt ball of radius R on an FCC lattice of spacing a (cubic cell), centred at c.
Points fcc_ball(double R, double a, std::array<double, 3> c) {
  const auto n = static_cast<std::size_t>(std::ceil(2 * R / a)) + 1;
  const double half = 0.5 * static_cast<double>(n) * a;
  const sph::icgen::LatticeSpec ls{{c[0] - half, c[1] - half, c[2] - half}, {n, n, n}, a};
  Points pts;
  for (const auto& q : sph::icgen::fcc_lattice(ls)) {
    const double dx = q[0] - c[0], dy = q[1] - c[1], dz = q[2] - c[2];
    if (dx * dx + dy * dy + dz * dz <= R * R) pts.push_back(q);
  }
  return pts;
}

// Every field of `a` is in `b` with the same bits.
void expect_same_fields(const sph::Particles& a, const sph::Particles& b, const std::string& what) {
  sph::test::expect_same_bits(a, b, what);
}

// Two basalt balls of 1 m in contact, meeting at 1 km/s.
sph::io::Snapshot two_balls() {
  const double a = 0.25;
  Points pts = fcc_ball(1.0, a, {-1.0, 0, 0});
  const std::size_t first = pts.size();
  for (const auto& q : fcc_ball(1.0, a, {1.0 + 0.5 * a, 0.2, 0})) pts.push_back(q);
  sph::io::Snapshot ic = basalt_body(pts, 4 / (a * a * a), 1.487, 3);
  auto v = ic.particles.vec(Field::velocity);
  for (std::size_t i = 0; i < pts.size(); ++i) v.x[i] = i < first ? 500.0 : -500.0;
  return ic;
}

// ---- strength with G = 0 and Y = 0 is hydro, bit for bit ------------------------------------
TEST(StrengthElastic, ZeroShearModulusAndYieldGiveTheHydroRunBitForBit) {
  // Two basalt balls in contact at 1 km/s with viscosity: the stage runs (every solid pair
  // summed, S integrated, the yield limit applied) but with G = 0 S stays 0 and with Y = 0
  // no tension is allowed, so every value must equal the run without [strength]. With the
  // real basalt G and Y the same run must differ (the test can fail).
  const sph::io::Snapshot ic = two_balls();
  for (const bool bins : {false, true}) {
    const std::string base = std::string("[run]\nt_end = 2e-4\nsnapshot_every = 1e-4\n") +
                             "checkpoint_every = 0\ntime_bins = " + (bins ? "true" : "false") +
                             "\n[hydro]\n[artificial_viscosity]\n";
    const auto hydro = run(base, ic);
    const auto zero = run(base +
                              "[strength]\n[materials.103]\nshear_modulus = 0.0\n"
                              "yield_strength = 0.0\n",
                          ic);
    const auto solid = run(base + "[strength]\n", ic);
    ASSERT_EQ(hydro.size(), zero.size());
    ASSERT_EQ(hydro.size(), 3u);
    for (std::size_t k = 0; k < hydro.size(); ++k) {
      const auto& ph = hydro[k].particles;
      const auto& pz = zero[k].particles;
      ASSERT_EQ(hydro[k].header.time, zero[k].header.time);
      expect_same_fields(ph, pz, std::string(bins ? "bins, " : "") + "output " + std::to_string(k));
      for (int c = 0; c < 6; ++c)
        for (double s : pz.component(Field::deviatoric_stress, c)) ASSERT_EQ(s, 0.0);
    }
    const auto xs = solid.back().particles.vec(Field::position).x;
    const auto xh = hydro.back().particles.vec(Field::position).x;
    EXPECT_FALSE(std::equal(xs.begin(), xs.end(), xh.begin()));
  }
}

// ---- a spinning elastic ball keeps its angular momentum ---------------------------------------
// Basalt balls of 1 m radius on an FCC lattice, spinning rigidly about z at omega, no gravity.
sph::io::Snapshot spinning_ball(double a, double omega) {
  const Points pts = fcc_ball(1.0, a, {0, 0, 0});
  sph::io::Snapshot ic = basalt_body(pts, 4 / (a * a * a), 1.487, 3);
  auto v = ic.particles.vec(Field::velocity);
  const auto x = std::as_const(ic.particles).vec(Field::position);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    v.x[i] = -omega * x.y[i];
    v.y[i] = omega * x.x[i];
  }
  return ic;
}

double largest_von_mises(const sph::Particles& p) {
  double j2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double s2 = 0;
    for (int c = 0; c < 6; ++c) {
      const double s = p.component(Field::deviatoric_stress, c)[i];
      s2 += (c < 3 ? 0.5 : 1.0) * s * s;
    }
    j2 = std::max(j2, s2);
  }
  return std::sqrt(3 * j2);
}

TEST(StrengthElastic, RotatingElasticBallKeepsItsAngularMomentumAndStaysElastic) {
  // 1.1k particles at 200 rad/s (200 m/s at the equator): the centrifugal stress, of order
  // rho Omega^2 R^2 = 0.1 GPa, is far below Y = 3.5 GPa, so the ball swells and rings
  // elastically. The stress force S C grad W is not central, but with the corrected gradients
  // (C = M^-T, M weighted as the force is) each particle's torque sum_j r_ij x S C grad W is
  // S's antisymmetric part, zero (Bonet & Lok 1999): angular momentum holds to round-off
  // where every particle is corrected. The issue asks 1e-3 over one rotation.
  const double omega = 200, period = 2 * M_PI / omega;
  const std::string scene = "[run]\nt_end = " + num(period) +
                            "\nsnapshot_every = " + num(period / 4) +
                            "\ncheckpoint_every = 0\n[hydro]\ndensity_estimate = "
                            "\"continuity\"\n[artificial_viscosity]\n[strength]\n";
  const sph::scene::Scene sc = sph::scene::parse_scene(scene, "spin.toml", ".");
  sph::integrator::RunOptions opt;
  opt.progress = false;
  opt.write_files = false;
  double stress = 0;
  opt.on_output = [&](const sph::io::Snapshot& s) {
    stress = std::max(stress, largest_von_mises(s.particles));
  };
  const sph::io::Snapshot ic = spinning_ball(2.0 / 8, omega);
  const auto summary = sph::integrator::run_scene(sc, ic, opt);
  std::printf(
      "spinning basalt ball, %zu particles, %ld steps: |dL|/L %.2e, energy %.2e, "
      "largest sqrt(3 J2) %.3g Pa\n",
      ic.particles.size(), summary.steps, summary.angular_momentum_drift, summary.energy_drift,
      stress);
  EXPECT_LT(summary.angular_momentum_drift, 1e-3);
  // Stressed as the centrifugal load says (~1e8 Pa), and not beyond it: with the corrected
  // velocity gradient but plain force gradients, or without the correction's gain in the
  // signal speed, the stress grew at the surface shells to the yield strength within a
  // quarter turn (the test then fails here).
  EXPECT_GT(stress, 1e7);
  EXPECT_LT(stress, 3e8);
  // Energy over the run: the hard-case measure; without shocks, the time
  // integration's error (measured 2e-6 at 3.6k particles).
  EXPECT_LT(summary.energy_drift, 1e-4);
}

TEST(StrengthElastic, AStressedBallTurningRigidlyCarriesItsStressAlong) {
  // The Jaumann terms in the whole loop: a ball holding S0 = s0 diag(1, -1, 0), turning at
  // omega with G = 0 (no elastic response: dS/dt = W S - S W only) and s0 = 1 kPa. After a
  // turn by theta the stress must have turned with the body, Q S0 Q^T = s0 [[cos 2 theta,
  // sin 2 theta, 0], [sin 2 theta, -cos 2 theta, 0], 0]; the other sign of the rotation terms
  // gives S_xy = -s0 sin 2 theta. With G = 0 the ball is a fluid (with tension): its spin
  // deforms it by ~(omega t)^2 R, which changes its local rotation rate, so the turn is kept
  // short, theta = 2 pi/64 (measured: S_xy 0.2% below s0 sin 2 theta; at 2 pi/8 the lag is
  // 6.5%, growing as theta^3 as the deformation does, and does not change with the step).
  // Tolerances: 2% of s0 sin 2 theta for S_xy, 1% of s0 for S_xx and S_yy, on the means over
  // the particles inside 0.7 R.
  const double omega = 200, s0 = 1e3, theta = 2 * M_PI / 64, t_end = theta / omega;
  sph::io::Snapshot ic = spinning_ball(2.0 / 8, omega);
  auto& p = ic.particles;
  p.require(Field::deviatoric_stress);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.component(Field::deviatoric_stress, 0)[i] = s0;
    p.component(Field::deviatoric_stress, 1)[i] = -s0;
  }
  const std::string scene = "[run]\nt_end = " + num(t_end) +
                            "\ncheckpoint_every = 0\n[hydro]\ndensity_estimate = "
                            "\"continuity\"\n[strength]\n[materials.103]\nshear_modulus = "
                            "0.0\nyield_strength = 1e12\n";
  const auto out = run(scene, ic);
  const auto& e = out.back().particles;
  double xx = 0, yy = 0, xy = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const auto x = e.vec(Field::position);
    if (x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i] > 0.49) continue;
    xx += e.component(Field::deviatoric_stress, 0)[i];
    yy += e.component(Field::deviatoric_stress, 1)[i];
    xy += e.component(Field::deviatoric_stress, 3)[i];
    ++count;
  }
  ASSERT_GT(count, 50u);
  const double n_inner = static_cast<double>(count);
  xx /= n_inner, yy /= n_inner, xy /= n_inner;
  const double c2 = std::cos(2 * theta), s2 = std::sin(2 * theta);
  std::printf(
      "stressed ball after 1/64 turn: S_xx %.4g, S_yy %.4g, S_xy %.4g (exact %.4g, "
      "%.4g, %.4g)\n",
      xx, yy, xy, s0 * c2, -s0 * c2, s0 * s2);
  EXPECT_NEAR(xy, s0 * s2, 0.02 * s0 * s2);
  EXPECT_NEAR(xx, s0 * c2, 0.01 * s0);
  EXPECT_NEAR(yy, -s0 * c2, 0.01 * s0);
}

}  // namespace

namespace {

// ---- reproducible: thread count and resume -------------------------------------------------
// The two balls with strength, the continuity density and viscosity: every field the stage
// adds (S, its half-step copy, d rho/dt, rho's half-step copy) must follow the thread-count and
// resume guarantees of the hydro runs.

sph::scene::Scene solid_scene(const sph::test::TempDir& dir, const std::string& name, bool bins) {
  sph::scene::Scene s = sph::scene::parse_scene(
      std::string("[run]\nt_end = 4e-4\nsnapshot_every = 2e-4\ncheckpoint_every = 0\n") +
          "time_bins = " + (bins ? "true" : "false") +
          "\n[hydro]\ndensity_estimate = \"continuity\"\n[artificial_viscosity]\n[strength]\n",
      "solid.toml", dir.path().string());
  s.run.output_dir = dir.file(name);
  return s;
}

void expect_reproducible(bool bins) {
  sph::test::TempDir dir;
  const auto end = sph::test::expect_thread_and_resume_reproducible(
      [&](const std::string& name) { return solid_scene(dir, name, bins); }, two_balls());
  EXPECT_TRUE(end.particles.has(Field::deviatoric_stress));
}

TEST(StrengthElastic, OneAndTwoThreadsAndAResumeGiveTheSameBits) {
  expect_reproducible(false);
}

TEST(StrengthElastic, OneAndTwoThreadsAndAResumeGiveTheSameBitsWithTimeBins) {
  // The continuity density of inactive particles is predicted by the leapfrog with the other
  // kicked values and h follows it (Simulation::binned_step).
  expect_reproducible(true);
}

}  // namespace

namespace {

// ---- the yield limit in a run ----------------------------------------------------------------
// The 2D shear wave of above at 10 m/s (stress amplitude rho c_S v = 78 MPa) in a basalt whose
// yield strength is lowered to 10 MPa: the stress must be cut back onto the von Mises surface,
// sqrt(3 J2) <= Y_i at every output (radial return lands on it: equal to Y_i to round-off,
// 1e-12 relative), and reach it (the wave is plastic). Y_i = Y (1 - u_i/u_melt) is each
// particle's own (plastic work heats it: u ~ 0.3 J/kg lowers Y by 1e-7, far beyond round-off). The
// cut dissipates the elastic energy stored in u (nothing is removed from the total): energy holds
// to 1e-3 over half a period (measured 2.8e-5 with radial return, 4.2e-5 with Benz & Asphaug's
// factor). With Benz & Asphaug's factor the stress lands inside.
struct YieldRun {
  double largest = 0, energy = 0;  // largest is sqrt(3 J2) / Y_i, Y_i the particle's own
  double plastic = 0;              // the largest accumulated plastic strain
};
YieldRun plastic_shear_wave(const std::string& scaling) {
  const ShearWave w = shear_wave(10.0, 0.5, 1.0 / 40);
  const std::string scene =
      w.scene + "yield_scaling = \"" + scaling + "\"\n[materials.103]\nyield_strength = 1e7\n";
  const sph::scene::Scene sc = sph::scene::parse_scene(scene, "plastic.toml", ".");
  YieldRun r;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  opt.write_files = false;
  opt.on_output = [&](const sph::io::Snapshot& s) {
    const auto& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      double j2 = 0;
      for (int c = 0; c < 6; ++c) {
        const double sc_ = p.component(Field::deviatoric_stress, c)[i];
        j2 += (c < 3 ? 0.5 : 1.0) * sc_ * sc_;
      }
      const double Y_i = 1e7 * (1 - p.real(Field::internal_energy)[i] / 3.4e6);  // basalt u_melt
      r.largest = std::max(r.largest, std::sqrt(3 * j2) / Y_i);
      if (p.has(Field::plastic_strain))
        r.plastic = std::max(r.plastic, p.real(Field::plastic_strain)[i]);
    }
  };
  r.energy = sph::integrator::run_scene(sc, w.ic, opt).energy_drift;
  return r;
}

// A checkpoint of a run with time bins and [strength] that lacks a particle's step-begin
// stress or density (older versions did not write them) cannot continue exactly: the resume
// is refused naming the file and the dataset, instead of starting those particles from zeros.
TEST(StrengthElastic, ResumeWithTimeBinsRefusesACheckpointWithoutStepBeginCopies) {
  for (const char* dataset : {"StepBeginDeviatoricStresses", "StepBeginDensities"}) {
    sph::test::TempDir dir;
    sph::scene::Scene part = solid_scene(dir, "parts", true);
    part.run.checkpoint_every = 1e-9;
    part.run.max_steps = 4;
    sph::integrator::RunOptions opt;
    opt.progress = false;
    sph::integrator::run_scene(part, two_balls(), opt);
    const std::string checkpoint = part.run.output_dir + "/checkpoint.h5";
    const hid_t file = H5Fopen(checkpoint.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    ASSERT_GE(H5Ldelete(file, (std::string("/PartType0/") + dataset).c_str(), H5P_DEFAULT), 0)
        << dataset << " is not in the checkpoint";
    H5Fclose(file);
    part.run.max_steps = 0;
    sph::integrator::RunOptions ropt = opt;
    ropt.resume_dir = part.run.output_dir;
    try {
      sph::integrator::resume_scene(part, ropt);
      ADD_FAILURE() << "resumed without " << dataset;
    } catch (const sph::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("checkpoint.h5"), std::string::npos) << what;
      EXPECT_NE(what.find(dataset), std::string::npos) << what;
    }
  }
}

TEST(StrengthElastic, AStrongShearWaveIsCutBackOntoTheYieldSurface) {
  const YieldRun radial = plastic_shear_wave("radial_return");
  const YieldRun ba = plastic_shear_wave("benz_asphaug");
  std::printf(
      "plastic shear wave: largest sqrt(3 J2)/Y %.15g (radial return), %.6g "
      "(Benz & Asphaug); energy %.2e, %.2e; largest plastic strain %.3e, %.3e\n",
      radial.largest, ba.largest, radial.energy, ba.energy, radial.plastic, ba.plastic);
  EXPECT_LE(radial.largest, 1 + 1e-12);
  EXPECT_GE(radial.largest, 1 - 1e-12);
  EXPECT_LT(ba.largest, 1.0);
  EXPECT_LT(radial.energy, 1e-3);
  EXPECT_LT(ba.energy, 1e-3);
  // PlasticStrains. Y = 10 MPa holds a shear stress of at most Y/sqrt(3), so the wave cannot
  // stop within half a period as an elastic one would: at an antinode (v_y = A, k = 2 pi/L)
  // the velocity falls by at most t k Y/(sqrt(3) rho) and the equivalent strain rate is
  // k v/sqrt(3). Over t = T/2, less the yield strain Y/(3G), the plastic strain lies between
  //   upper = k A t/sqrt(3) (no deceleration; |v| cannot grow) = 6.24e-3 and
  //   lower = k A t/sqrt(3) - k^2 Y t^2/(6 rho) - Y/(3G) = 5.37e-3 (the largest deceleration).
  // Measured 6.07e-3 (radial return), 6.19e-3 (Benz & Asphaug). (Before S was staged, a
  // closing kick counted only its own half of each step's cut: 3.05e-3, and a bound taken
  // from an elastic wave's strain path, 4.0e-3, that a perfectly plastic wave does not obey.)
  const double t = 0.5 / kCS, k = 2 * M_PI, A = 10.0, Y = 1e7;
  const double upper = k * A * t / std::sqrt(3.0);
  const double lower = upper - k * k * Y * t * t / (6 * kRho0) - Y / (3 * kG);
  EXPECT_LT(radial.plastic, upper);
  EXPECT_GT(radial.plastic, lower);
  EXPECT_LT(ba.plastic, upper);
  EXPECT_GT(ba.plastic, lower);
}

}  // namespace
