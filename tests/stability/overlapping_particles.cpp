// Stability case 4 (issue 8, item 7): particles that start overlapping or in a nearly
// degenerate lattice. Ideal gas (gamma 5/3), rho0 = 1, P0 = 1 (u = 1.5, c = 1.29) at rest in
// the periodic unit box on an 8^3 cubic lattice (a = 0.125), cubic spline, 48 neighbours.
//  A. Eight exact duplicates (same position as a lattice particle, new IDs) and eight
//     near-duplicates (offset 1e-9 a): r = 0 pairs are left out of the force sum
//     (physics/hydro/forces.cpp, r2 != 0) but counted in the density, so a duplicate pair
//     acts as one particle of twice the mass; a near pair feels grad W ~ r -> 0 and is not
//     singular. Either the run proceeds with finite values, or it must stop with
//     NumericalError naming particle, step and time; the test asserts which, and that
//     it proceeds (the preferred outcome, what the code does today).
//  B. A nearly degenerate lattice: every second z-plane moved to 1e-6 a above its lower
//     neighbour, so the planes come in coincident pairs (the layout has the same mean density
//     but SPH sees doubled-mass sheets a distance 2a apart). Pressure pushes the pairs apart.
// Both to t = 0.4 (four sound crossings of a).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/icgen/lattice.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

constexpr double kT = 0.4;
constexpr std::size_t kSide = 8;
constexpr double kA = 1.0 / kSide;

const char* kScene = R"([run]
t_end = 0.4
snapshot_every = 0.1
dimension = 3
checkpoint_every = 0
[box]
periodic = [1.0, 1.0, 1.0]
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

struct Outcome {
  bool proceeded = false;
  std::string error;
  sph::test::RunRecord rec;
  double wall = 0;
  long steps = 0;
  double close_start = 0, close_end = 0;  ///< fraction with a neighbour closer than 0.1 a
  double v_max = 0;                       ///< largest speed at the end
};

// Run the points; a NumericalError is caught and its message returned.
Outcome run_points(const std::vector<std::array<double, 3>>& pts, const std::string& dir) {
  sph::scene::Scene scene = sph::scene::parse_scene(kScene, "overlap.toml", dir);
  scene.run.output_dir = dir + "/out";
  // Equal masses: the total mass of the lattice, rho0 = 1 in the unit box, over N points.
  const double m = 1.0 / static_cast<double>(kSide * kSide * kSide);
  sph::io::Snapshot ic = sph::test::make_points(pts, m, 1.2348 * kA, 1.5, 0);
  ic.header.box_size = {1, 1, 1};
  ic.header.periodic = true;
  sph::integrator::RunOptions opt;
  opt.progress = false;
  Outcome o;
  o.close_start = sph::test::close_pair_fraction(ic.particles, 0.1 * kA, {1, 1, 1});
  const auto t0 = std::chrono::steady_clock::now();
  try {
    o.steps = sph::integrator::run_scene(scene, std::move(ic), opt).steps;
    o.proceeded = true;
  } catch (const sph::NumericalError& e) {
    o.error = e.what();
  }
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.proceeded) {
    // Bounds: density in [0.3, 4] (the lattice's 1 with a doubled-mass kernel peak at a
    // duplicate, ~2, and the sheets' modulation, measured within [0.5, 2.5]); u in [1, 3]
    // (u0 = 1.5; relaxing the overlaps releases pressure work of order P0 V per particle,
    // ~u0, so a factor 2 either way); dt >= 1e-4 (the CFL step is 0.4 H / v_sig ~ 0.04;
    // overlaps must not drag it down); energy within 1e-3 (the global step on a mildly
    // moving gas; measured ~1e-5).
    sph::test::StabilityBounds b;
    b.rho = {0.3, 4.0};
    b.u = {1.0, 3.0};
    b.dt_floor = 1e-4;
    b.energy_bound = 1e-3;
    b.snapshot_every = 0.1;
    b.t_end = kT;
    o.rec = sph::test::check_run(scene.run.output_dir, b);
    const sph::io::Snapshot end = sph::icgen::last_snapshot(scene.run.output_dir);
    o.close_end = sph::test::close_pair_fraction(end.particles, 0.1 * kA, {1, 1, 1});
    const auto v = end.particles.vec(sph::Field::velocity);
    for (std::size_t i = 0; i < end.particles.size(); ++i)
      o.v_max = std::max(o.v_max, std::sqrt(v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i]));
  }
  return o;
}

void expect_names_particle_step_time(const std::string& message) {
  EXPECT_NE(message.find("particle ID"), std::string::npos) << message;
  EXPECT_NE(message.find("step"), std::string::npos) << message;
  EXPECT_NE(message.find("t = "), std::string::npos) << message;
}

std::vector<std::array<double, 3>> lattice() {
  return sph::icgen::cubic_lattice({{0, 0, 0}, {kSide, kSide, kSide}, kA});
}

TEST(StabilityOverlap, ExactAndNearDuplicatesProceed) {
  auto pts = lattice();
  const std::size_t n0 = pts.size();
  for (std::size_t k = 0; k < 8; ++k) {
    const auto& q = pts[k * 97 % n0];       // exact copies, spread over the box
    pts.push_back(q);
    const auto& r = pts[(k * 131 + 50) % n0];  // near copies: 1e-9 a along a diagonal
    pts.push_back({r[0] + 1e-9 * kA, r[1] + 1e-9 * kA, r[2]});
  }
  sph::test::TempDir dir;
  const Outcome o = run_points(pts, dir.path().string());
  std::printf("overlap A (%zu particles, 8 exact + 8 near duplicates): %s; %ld steps, %.1f s "
              "wall; rho %.3f..%.3f, u %.3f..%.3f, dt_min %.3g, energy error %.2e; close (< 0.1 a) "
              "%.3f -> %.3f, v_max %.3f\n",
              pts.size(), o.proceeded ? "proceeded" : o.error.c_str(), o.steps, o.wall,
              o.rec.rho.lo, o.rec.rho.hi, o.rec.u.lo, o.rec.u.hi, o.rec.dt_min,
              o.rec.energy_error, o.close_start, o.close_end, o.v_max);
  if (!o.proceeded) expect_names_particle_step_time(o.error);
  EXPECT_TRUE(o.proceeded) << "expected the run to proceed: " << o.error;
}

TEST(StabilityOverlap, NearlyDegenerateLatticeProceeds) {
  auto pts = lattice();
  for (auto& q : pts) {
    const auto plane = static_cast<std::size_t>(std::floor(q[2] / kA));
    if (plane % 2 == 1) q[2] -= kA * (1 - 1e-6);  // onto the plane below, 1e-6 a above it
  }
  sph::test::TempDir dir;
  const Outcome o = run_points(pts, dir.path().string());
  std::printf("overlap B (%zu particles, z-planes paired at 1e-6 a): %s; %ld steps, %.1f s "
              "wall; rho %.3f..%.3f, u %.3f..%.3f, dt_min %.3g, energy error %.2e; close (< 0.1 a) "
              "%.3f -> %.3f, v_max %.3f\n",
              pts.size(), o.proceeded ? "proceeded" : o.error.c_str(), o.steps, o.wall,
              o.rec.rho.lo, o.rec.rho.hi, o.rec.u.lo, o.rec.u.hi, o.rec.dt_min,
              o.rec.energy_error, o.close_start, o.close_end, o.v_max);
  if (!o.proceeded) expect_names_particle_step_time(o.error);
  EXPECT_TRUE(o.proceeded) << "expected the run to proceed: " << o.error;
}

}  // namespace
