// Stability case 5 (issue 8, item 6): cold expanded Tillotson material in tension. Basalt
// (material 103, rho0 = 2700 kg/m^3, A = 2.67e10 Pa) at rho = 0.9 rho0, u = 0: the raw
// Tillotson pressure there is A (eta - 1) + B (eta - 1)^2 ~ -2.4e9 Pa (tension), which the
// documented floor P_min = 0 (eos/tillotson.hpp: P = max(P, P_min), WoMa's choice, against
// the SPH tensile instability) turns into P = 0. A periodic box of 4^3 FCC cells (a = 2 m,
// 256 particles), positions jittered by up to 5% of a and random velocities up to 50 m/s per
// component (seeded), to t = 0.01 s (a displacement of up to 0.9 m, 60% of the nearest-
// neighbour distance d0 = a / sqrt(2)): particles meet, are compressed above rho0 locally (P > 0 on the
// compressed branch) and are pushed apart again; with tension allowed they would instead be
// pulled into pairs and clumps (Swegle et al. 1995; Monaghan 2000).
// Checks: P >= 0 for every particle in every snapshot; the clumping measure (fraction of
// particles whose nearest neighbour is closer than 0.5 d0) stays below 5%.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "sph/icgen/lattice.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.01;
constexpr double kRho0 = 2700, kA = 2.0;
constexpr std::size_t kCells = 4;
constexpr double kL = kCells * kA;

const char* kScene = R"([run]
t_end = 0.01
snapshot_every = 0.0025
dimension = 3
checkpoint_every = 0
[box]
periodic = [8.0, 8.0, 8.0]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.5
beta = 3.0
balsara = true
)";

TEST(StabilityTillotsonTension, PressureFloorHoldsNoClumping) {
  auto pts = sph::icgen::fcc_lattice({{0, 0, 0}, {kCells, kCells, kCells}, kA});
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> jitter(-0.05 * kA, 0.05 * kA), vel(-50.0, 50.0);
  for (auto& q : pts)
    for (double& c : q) c = std::fmod(c + jitter(rng) + kL, kL);
  const double rho = 0.9 * kRho0;
  const double m = rho * kA * kA * kA / 4;
  sph::io::Snapshot ic = sph::test::make_points(pts, m, 1.2348 * kA / std::cbrt(4.0), 0.0, 103);
  ic.header.box_size = {kL, kL, kL};
  ic.header.periodic = true;
  auto v = ic.particles.vec(sph::Field::velocity);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    v.x[i] = vel(rng);
    v.y[i] = vel(rng);
    v.z[i] = vel(rng);
  }
  const double d0 = kA / std::sqrt(2.0);
  const double clump0 = sph::test::close_pair_fraction(ic.particles, 0.5 * d0, {kL, kL, kL});

  sph::test::TempDir dir;
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "tension.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  sph::integrator::RunOptions opt;
  opt.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = sph::integrator::run_scene(scene, std::move(ic), opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Bounds:
  //  - density in [0.5, 1.3] rho0: compression is resisted by the stiff compressed branch
  //    (1% of c gives ~1% above rho0; 1.3 is a runaway), expansion is not resisted at all
  //    (P = 0 in tension), so the random flow opens voids ballistically: a kernel sum over
  //    a region dilated by the displacement (<= 0.9 m against H ~ 2.8 m) drops by ~30% at
  //    most; 0.5 rho0 leaves a margin (measured ~0.75 rho0);
  //  - u in [0, v_max0^2 = 7500 J/kg]: a colliding pair's kinetic energy in its centre-of-
  //    mass frame is at most m v_max0^2 (v_max0 = 50 sqrt(3) m/s); viscosity can put at
  //    most that into one particle in a single pair collision (measured ~2.9e3 J/kg);
  //  - dt >= 1e-6 s: the CFL step at c >= sqrt(A / rho0) = 3.1 km/s (the sound-speed floor)
  //    and H ~ 2.8 m is ~ 1.8e-4 s;
  //  - energy within 1e-2 of the (small, kinetic-only) initial energy: P = 0 with a
  //    floor leaves only viscosity and the compressed branch to exchange energy.
  sph::test::StabilityBounds b;
  b.rho = {0.5 * kRho0, 1.3 * kRho0};
  b.u = {0.0, 7500.0};
  b.dt_floor = 1e-6;
  b.energy_bound = 1e-2;
  b.snapshot_every = 0.0025;
  b.t_end = kT;
  const auto rec = sph::test::check_run(scene.run.output_dir, b);

  double P_min = 1e300, P_max = -1e300, clump_max = 0;
  std::size_t negative = 0;
  for (const auto& f : sph::test::snapshot_files(scene.run.output_dir)) {
    const sph::io::Snapshot s = sph::io::read_snapshot(f);
    ASSERT_TRUE(s.particles.has(sph::Field::pressure)) << f;
    for (double P : s.particles.real(sph::Field::pressure)) {
      P_min = std::min(P_min, P);
      P_max = std::max(P_max, P);
      negative += P < 0 ? 1 : 0;
    }
    clump_max = std::max(clump_max,
                         sph::test::close_pair_fraction(s.particles, 0.5 * d0, {kL, kL, kL}));
  }
  std::printf("Tillotson tension %zu particles: %ld steps, %.1f s wall; rho/rho0 %.4f..%.4f, "
              "u %.3g..%.3g J/kg, dt_min %.3g s, energy error %.2e; P %.3g..%.3g Pa (%zu "
              "negative); nearest neighbour < 0.5 d0: %.4f at the start, worst %.4f\n",
              pts.size(), summary.steps, wall, rec.rho.lo / kRho0, rec.rho.hi / kRho0, rec.u.lo,
              rec.u.hi, rec.dt_min, rec.energy_error, P_min, P_max, negative, clump0, clump_max);
  // The floor is exact (P = max(P, P_min) with P_min = 0): no negative pressure at all.
  EXPECT_EQ(negative, 0u);
  EXPECT_GE(P_min, 0.0);
  // Clumping: fewer than 5% of the particles with a neighbour inside 0.5 d0 (the jittered
  // start has none; random encounters at ~1% of c, resisted by viscosity and the compressed
  // branch, bring a few particles that close at most; tensile pairing would take most).
  EXPECT_LT(clump_max, 0.05);
}

}  // namespace
