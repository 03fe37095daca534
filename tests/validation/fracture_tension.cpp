// [fracture] against the Weibull law and the crack-growth law of Benz & Asphaug (1994, 1995),
// issue 21: a periodic basalt block held in uniform hydrostatic tension. Every particle has
// the same state (rho below rho0 at u = 0: Tillotson P = A mu + B mu^2 < 0), so there is no
// force and the strain eps = -P / E (E = 9 K G / (3 K + G), K = rho c^2) is known; then
// - the flaws seeded at run start (the IC has none) that activate are those of the Weibull
//   law: the body's thresholds are eps_j = (j / (k V))^(1/m), so floor(k V eps^m) of them
//   lie at or below eps (exact up to the one threshold next to eps);
// - each particle with n active flaws grows D^(1/3) at n 0.4 c_L / H: checked after 2e-5 s,
//   while D < 0.01 keeps c_L (which takes G (1 - D)) and the pressures within 0.5% of their
//   start (1% tolerance);
// - later, D never exceeds the active fraction n_act / n_flaws, and fully damaged matter
//   carries no tension;
// - the run is the same bit for bit on 1 and 2 threads and when resumed, with and without
//   time bins (the flaw pool, the activated counts and D^(1/3) are in the checkpoints).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sph/eos/materials.hpp"
#include "sph/icgen/lattice.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/physics/fracture/config.hpp"
#include "sph/physics/fracture/damage.hpp"
#include "sph/scene/scene.hpp"
#include "support/basalt_body.hpp"
#include "support/reproducible_run.hpp"
#include "support/temp_dir.hpp"

namespace {

using sph::Field;

constexpr double kRho0 = 2700;
constexpr std::size_t kCells = 8;
constexpr double kSide = 1.0, kDx = kSide / kCells;
// rho = rho0 (1 - 3e-4): P = -8 MPa, eps = 1.5e-4, ~16 of the 3196 flaws active.
constexpr double kStretch = 3e-4;
// rho = rho0 (1 - 1e-3): eps = 5e-4, beyond the body's strongest flaw ((3196 / (k V))^(1/9) =
// 2.7e-4): every flaw activates and every particle breaks.
constexpr double kBreak = 1e-3;

sph::io::Snapshot block(double stretch = kStretch) {
  const auto pts = sph::icgen::cubic_lattice({{0, 0, 0}, {kCells, kCells, kCells}, kDx});
  sph::io::Snapshot s =
      sph::test::basalt_body(pts, 1 / (kDx * kDx * kDx), 1.487, 3, kRho0 * (1 - stretch));
  s.header.periodic = true;
  s.header.box_size = {kSide, kSide, kSide};
  return s;
}

std::string scene_text(double t_end, double every, bool bins) {
  return "[run]\nt_end = " + std::to_string(t_end) + "\nsnapshot_every = " + std::to_string(every) +
         "\ncheckpoint_every = 0\ntime_bins = " + (bins ? "true" : "false") +
         "\n[box]\nperiodic = [1.0, 1.0, 1.0]\n"
         "[hydro]\ndensity_estimate = \"continuity\"\n[artificial_viscosity]\n[strength]\n"
         "[fracture]\nseed = 5\n";
}

std::vector<sph::io::Snapshot> run(const std::string& text, double stretch = kStretch) {
  const sph::scene::Scene scene = sph::scene::parse_scene(text, "fracture.toml", ".");
  std::vector<sph::io::Snapshot> out;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  opt.write_files = false;
  opt.on_output = [&](const sph::io::Snapshot& s) { out.push_back(s); };
  sph::integrator::run_scene(scene, block(stretch), opt);
  return out;
}

TEST(FractureTension, ActivatedFlawsFollowTheWeibullLawAndCracksGrowAtTheirSpeed) {
  const auto out = run(scene_text(2e-5, 2e-5, false));
  ASSERT_EQ(out.size(), 2u);
  const auto& p0 = out.front().particles;
  const auto& p1 = out.back().particles;
  ASSERT_TRUE(p0.has(Field::flaw_count));
  ASSERT_TRUE(p0.has(Field::activation_thresholds));
  const auto materials = sph::eos::Materials::with_builtins();
  const auto& basalt = materials.material(103).solid;
  const std::size_t n = p0.size();

  // The strain of the uniform state, from its pressure and sound speed.
  const double P = p0.real(Field::pressure)[0], c = p0.real(Field::sound_speed)[0];
  const double rho = p0.real(Field::density)[0];
  ASSERT_LT(P, 0);
  const double E = sph::physics::fracture::young_modulus(rho * c * c, basalt.shear_modulus);
  const double eps = -P / E;
  double V = 0;
  for (std::size_t i = 0; i < n; ++i) V += p0.real(Field::mass)[i] / rho;
  const double weibull = basalt.weibull_k * V * std::pow(eps, basalt.weibull_m);
  long active = 0;
  for (std::size_t i = 0; i < n; ++i) active += p0.integer(Field::active_flaw_count)[i];
  std::printf("tension %.4g Pa, eps %.4g: %ld flaws active, k V eps^m = %.3f (%zu particles)\n", P,
              eps, active, weibull, n);
  ASSERT_GT(weibull, 5.0);  // the test needs a few
  EXPECT_LE(std::abs(static_cast<double>(active) - std::floor(weibull)), 1.0);

  // Growth at n 0.4 c_L / H over t1 (D stayed below 1e-2: the rate is that of the start).
  const double t1 = out.back().header.time;
  const double gamma = sph::kernels::kernel_gamma(sph::kernels::KernelType::wendland_c2, 3);
  const double cL = std::sqrt(c * c + 4 * basalt.shear_modulus / (3 * rho));
  std::size_t growing = 0;
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Particles keep their order between the two outputs only up to the Morton sort: by ID.
    const auto id = p0.integer(Field::particle_id)[i];
    std::size_t j = 0;
    while (p1.integer(Field::particle_id)[j] != id) ++j;
    const auto n_act = p1.integer(Field::active_flaw_count)[j];
    const double d = std::cbrt(p1.real(Field::damage)[j]);
    if (n_act == 0) {
      EXPECT_EQ(p1.real(Field::damage)[j], 0.0) << "particle " << id;
      continue;
    }
    ++growing;
    const double H = gamma * p0.real(Field::smoothing_length)[i];
    const double expected = static_cast<double>(n_act) * 0.4 * cL * t1 / H;
    ASSERT_LT(p1.real(Field::damage)[j], 1e-2);
    worst = std::max(worst, std::abs(d / expected - 1));
  }
  std::printf("%zu particles damaging; D^(1/3) against n 0.4 c_L t / H: worst %.3g\n", growing,
              worst);
  EXPECT_GT(growing, 0u);
  EXPECT_LT(worst, 0.01);
}

// D <= n_act / n_flaws at every output; returns the particles damaged at the end.
std::size_t check_damage_cap(const std::vector<sph::io::Snapshot>& out) {
  std::size_t damaged = 0;
  for (const auto& s : out) {
    const auto& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double D = p.real(Field::damage)[i];
      const auto n_act = p.integer(Field::active_flaw_count)[i];
      const auto n_flaws = p.integer(Field::flaw_count)[i];
      EXPECT_GE(D, 0.0);
      EXPECT_LE(D, static_cast<double>(n_act) / static_cast<double>(n_flaws) * (1 + 1e-15))
          << "t = " << s.header.time << ", particle " << p.integer(Field::particle_id)[i];
      if (&s == &out.back() && D > 0) ++damaged;
    }
  }
  return damaged;
}

TEST(FractureTension, DamageStaysWithinTheActiveFraction) {
  const auto out = run(scene_text(3e-4, 1e-4, false));
  ASSERT_GE(out.size(), 4u);
  const std::size_t damaged = check_damage_cap(out);
  std::printf("after %.3g s at eps = 1.5e-4: %zu of %zu particles damaged\n",
              out.back().header.time, damaged, out.back().particles.size());
  EXPECT_GT(damaged, 0u);
}

TEST(FractureTension, BeyondTheStrongestFlawEverythingBreaksAndHoldsNoTension) {
  // Every flaw active: each particle's D^(1/3) reaches 1 within H / (0.4 c_L) = 1.6e-4 s
  // (one flaw; faster with more); then P = 0 (tension gone, no compression made) and S = 0
  // in the force: the block is rubble at rest.
  const auto out = run(scene_text(4e-4, 2e-5, false), kBreak);
  check_damage_cap(out);
  // Energy: damage changes the pressure that the momentum and the energy equation share, so
  // E = sum m (v^2/2 + u) must hold to the leapfrog's error while the tension is released;
  // measured against the largest kinetic energy the release makes.
  auto energy = [](const sph::Particles& q, bool kinetic_only) {
    const auto v = q.vec(Field::velocity);
    double E = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double v2 = v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
      E += q.real(Field::mass)[i] *
           (0.5 * v2 + (kinetic_only ? 0.0 : q.real(Field::internal_energy)[i]));
    }
    return E;
  };
  double worst_dE = 0, peak_kinetic = 0;
  const double E0 = energy(out.front().particles, false);
  for (const auto& s : out) {
    worst_dE = std::max(worst_dE, std::abs(energy(s.particles, false) - E0));
    peak_kinetic = std::max(peak_kinetic, energy(s.particles, true));
  }
  std::printf("energy: worst |E - E0| %.3g J against a peak kinetic energy of %.3g J\n", worst_dE,
              peak_kinetic);
  // Measured 1.7e-3 of it (0.24 J of 143 J); a damage step that made or destroyed energy,
  // as a floor would, would be of the order of the released elastic energy, i.e. of the
  // kinetic energy itself.
  EXPECT_LT(worst_dE, 1e-2 * peak_kinetic);
  const auto& p = out.back().particles;
  double worst_P = 0, fastest = 0;
  std::size_t broken = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.real(Field::damage)[i] == 1.0) ++broken;
    worst_P = std::min(worst_P, p.real(Field::pressure)[i]);
    const auto v = p.vec(Field::velocity);
    fastest = std::max(fastest, std::hypot(v.x[i], v.y[i], v.z[i]));
  }
  std::printf("eps 5e-4: %zu of %zu broken after %.3g s; lowest P %.3g Pa, fastest %.3g m/s\n",
              broken, p.size(), out.back().header.time, worst_P, fastest);
  EXPECT_EQ(broken, p.size());
  EXPECT_GE(worst_P, 0.0) << "fully damaged rock holds no tension";
}

TEST(FractureTension, WithoutFractureNothingOfItIsAllocated) {
  // The same block with [strength] only: no flaws drawn, no damage fields; its tension stays.
  std::string text = scene_text(2e-5, 2e-5, false);
  text = text.substr(0, text.find("[fracture]"));
  const auto out = run(text);
  for (Field f : sph::physics::fracture_fields)
    EXPECT_FALSE(out.back().particles.has(f)) << sph::info(f).name;
  EXPECT_LT(out.back().particles.real(Field::pressure)[0], 0);
}

// ---- reproducible ------------------------------------------------------------------------
void expect_reproducible(bool bins) {
  sph::test::TempDir dir;
  const auto end = sph::test::expect_thread_and_resume_reproducible(
      [&](const std::string& name) {
        sph::scene::Scene s = sph::scene::parse_scene(scene_text(1.5e-4, 5e-5, bins),
                                                      "fracture.toml", dir.path().string());
        s.run.output_dir = dir.file(name);
        return s;
      },
      block());
  double max_damage = 0;
  for (double D : end.particles.real(Field::damage)) max_damage = std::max(max_damage, D);
  EXPECT_GT(max_damage, 0.01) << "the comparison must cover damage";
}

TEST(FractureTension, OneAndTwoThreadsAndAResumeGiveTheSameBits) {
  expect_reproducible(false);
}

TEST(FractureTension, OneAndTwoThreadsAndAResumeGiveTheSameBitsWithTimeBins) {
  expect_reproducible(true);
}

}  // namespace
