// Splitting walk groups that mix compact matter with sparse debris (tree::split_mixed_groups,
// NeighbourSearch's split_ratio, GravityConfig::group_split_ratio). A walk gives every member
// of a group the candidates of its widest member; after a giant impact a few debris particles
// with h 10-100x their neighbours' then multiply the distance tests of their groups.
// Tolerances: the pieces' properties (partition, ratio, tight boxes) are exact; the neighbour
// sets equal brute force exactly (same floating-point test, supersets by construction); the
// density and hydro-force results are compared bit for bit, because each particle sums its own
// neighbours in ascending index order whatever group it was walked in; gravity changes only
// through which nodes the multipole criterion accepts for the smaller groups, so it is
// compared to direct summation at the tree's own accuracy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/forces.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "sph/tree/octree.hpp"

namespace {

using sph::Field;
using sph::Particles;
using sph::tree::Boundary;
using sph::tree::NeighbourMode;
using sph::tree::NeighbourSearch;

constexpr double pi = 3.14159265358979323846;
constexpr double factor = 2.0;  // support radius H = 2 h in the tree-only tests

// A ball of `n_ball` particles (radius 0.3, uniform) and `n_debris` in the shell
// 0.3 < r < 1.5 with number density falling as r^-4 from the ball's edge, as ejecta thin out
// away from a body; h from the local number density for ~50 neighbours within H = 2 h, +-10 %
// at random. Groups at the ball's edge then mix ball particles with debris whose H is 1.5-30x
// larger: the state of a body and its ejecta after an impact.
Particles debris_set(std::size_t n_ball, std::size_t n_debris, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = n_ball + n_debris;
  Particles p(n);
  for (Field f :
       {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
        Field::internal_energy, Field::density, Field::pressure, Field::sound_speed, Field::grad_h,
        Field::velocity_divergence, Field::velocity_curl, Field::neighbour_count,
        Field::acceleration, Field::internal_energy_rate, Field::signal_velocity})
    p.require(f);
  auto x = p.vec(Field::position);
  auto v = p.vec(Field::velocity);
  auto h = p.real(Field::smoothing_length);
  auto m = p.real(Field::mass);
  auto ue = p.real(Field::internal_energy);
  const double r_ball = 0.3, r_out = 1.5;
  // Debris: n(r) = A r^-4, so dN/dr ~ r^-2 and N = 4 pi A (1/r_ball - 1/r_out).
  const double A = static_cast<double>(n_debris) / (4 * pi * (1 / r_ball - 1 / r_out));
  for (std::size_t i = 0; i < n; ++i) {
    const bool ball = i < n_ball;
    const double r =
        ball ? r_ball * std::cbrt(u(rng)) : 1 / (1 / r_ball - u(rng) * (1 / r_ball - 1 / r_out));
    const double ct = 2 * u(rng) - 1, st = std::sqrt(1 - ct * ct), ph = 2 * pi * u(rng);
    x.x[i] = r * st * std::cos(ph);
    x.y[i] = r * st * std::sin(ph);
    x.z[i] = r * ct;
    const double number_density =
        ball ? static_cast<double>(n_ball) / (4.0 / 3.0 * pi * r_ball * r_ball * r_ball)
             : A / (r * r * r * r);
    h[i] = std::cbrt(3.0 * 50.0 / (4 * pi * number_density)) / factor * (0.9 + 0.2 * u(rng));
    for (int c = 0; c < 3; ++c) v[c][i] = 0.1 * (u(rng) - 0.5) - 0.2 * x[c][i];
    m[i] = 1.0 / static_cast<double>(n);
    ue[i] = 1.0;
  }
  sph::sort_by_morton(p);
  return p;
}

std::vector<sph::tree::Node> groups_of(const Particles& p, double ratio) {
  sph::tree::Octree t;
  t.build(p.vec(Field::position), p.real(Field::smoothing_length), factor, 16);
  return sph::tree::split_mixed_groups(sph::tree::group_nodes(t, 32), p.vec(Field::position),
                                       p.real(Field::smoothing_length), factor, ratio);
}

// Sum over groups of (members x candidates): the distance tests of the hydro loops.
std::uint64_t distance_tests(const NeighbourSearch& ns, NeighbourMode mode) {
  std::uint64_t tests = 0;
  std::vector<std::uint32_t> cand, stack;
  for (std::size_t g = 0; g < ns.group_count(); ++g) {
    ns.candidates(g, mode, cand, stack);
    tests += static_cast<std::uint64_t>(ns.group(g).count()) * cand.size();
  }
  return tests;
}

// The exact neighbour sets from the group walk: the test a hydro loop does.
std::vector<std::vector<std::uint32_t>> walk_sets(const NeighbourSearch& ns, sph::ConstVec3Span x,
                                                  std::span<const double> h, NeighbourMode mode) {
  std::vector<std::vector<std::uint32_t>> sets(x.x.size());
  ns.for_each_group(
      mode, [&](std::uint32_t first, std::uint32_t last, std::span<const std::uint32_t> cand) {
        for (std::uint32_t i = first; i < last; ++i)
          for (const std::uint32_t j : cand) {
            const double dx = x.x[i] - x.x[j], dy = x.y[i] - x.y[j], dz = x.z[i] - x.z[j];
            const double r =
                mode == NeighbourMode::gather ? factor * h[i] : factor * std::max(h[i], h[j]);
            if (dx * dx + dy * dy + dz * dz < r * r) sets[i].push_back(j);
          }
      });
  return sets;
}

TEST(TreeGroupSplit, PiecesPartitionInOrderWithinTheRatioAndTightBoxes) {
  const Particles p = debris_set(4000, 600, 1);
  const auto x = p.vec(Field::position);
  const auto h = p.real(Field::smoothing_length);
  const double ratio = 1.5;
  const auto unsplit = groups_of(p, 0.0);
  const auto split = groups_of(p, ratio);
  std::size_t mixed = 0;
  for (const auto& g : unsplit) {
    double lo = 1e300, hi = 0;
    for (std::uint32_t i = g.first; i < g.last; ++i) {
      lo = std::min(lo, factor * h[i]);
      hi = std::max(hi, factor * h[i]);
    }
    mixed += hi > ratio * lo ? 1 : 0;
  }
  ASSERT_GT(mixed, 10u) << "the set must have mixed groups for this test to mean anything";
  EXPECT_GT(split.size(), unsplit.size());
  std::uint32_t next = 0;
  for (const auto& g : split) {
    ASSERT_EQ(g.first, next) << "pieces must partition the particles in order";
    ASSERT_GT(g.last, g.first);
    next = g.last;
    double h_lo = 1e300, h_hi = 0;
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (std::uint32_t i = g.first; i < g.last; ++i) {
      h_lo = std::min(h_lo, factor * h[i]);
      h_hi = std::max(h_hi, factor * h[i]);
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[c][i]);
        hi[c] = std::max(hi[c], x[c][i]);
      }
    }
    EXPECT_EQ(g.h_max, h_hi);
    EXPECT_TRUE(g.count() == 1 || h_hi <= ratio * h_lo) << "piece " << g.first << "-" << g.last;
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(g.lo[c], lo[c]);
      EXPECT_EQ(g.hi[c], hi[c]);
    }
  }
  EXPECT_EQ(next, p.size());
}

TEST(TreeGroupSplit, NeighbourSetsStayExactAndDistanceTestsFall) {
  const Particles p = debris_set(4000, 600, 2);
  const auto x = p.vec(Field::position);
  const auto h = p.real(Field::smoothing_length);
  for (const auto mode : {NeighbourMode::gather, NeighbourMode::symmetric}) {
    const auto brute = sph::tree::brute_force_neighbours(x, h, factor, mode, Boundary::open());
    std::uint64_t tests[2] = {0, 0};
    for (const double ratio : {0.0, 1.5}) {
      NeighbourSearch ns(Boundary::open(), 16, 32, ratio);
      ns.build(x, h, factor);
      EXPECT_EQ(walk_sets(ns, x, h, mode), brute) << "ratio " << ratio;
      tests[ratio > 0 ? 1 : 0] = distance_tests(ns, mode);
    }
    // Measured here: 4.61e6 -> 1.92e6 tests (gather), 5.14e6 -> 2.45e6 (symmetric); the mixed
    // groups at the ball's edge hold most of the unsplit walk's tests. A split that does not
    // remove a third of them has failed.
    EXPECT_LT(3 * tests[1], 2 * tests[0]) << "unsplit " << tests[0] << ", split " << tests[1];
  }
}

TEST(TreeGroupSplit, UpdateSupportKeepsThePiecesAndRefreshesTheirRadius) {
  Particles p = debris_set(3000, 400, 3);
  const Particles& cp = p;
  NeighbourSearch ns(Boundary::open(), 16, 32, 1.5);
  ns.build(cp.vec(Field::position), cp.real(Field::smoothing_length), factor);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ranges;
  for (std::size_t g = 0; g < ns.group_count(); ++g)
    ranges.emplace_back(ns.group(g).first, ns.group(g).last);
  // Debris h halves, ball h grows: the ratios change, the pieces must not (group indices are
  // held across the smoothing-length iteration).
  auto h = p.real(Field::smoothing_length);
  const double h_med = [&] {
    std::vector<double> s(h.begin(), h.end());
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), s.end());
    return s[s.size() / 2];
  }();
  for (auto& v : h) v = v > 3 * h_med ? 0.5 * v : 1.2 * v;
  ns.update_support(cp.real(Field::smoothing_length), factor);
  ASSERT_EQ(ns.group_count(), ranges.size());
  for (std::size_t g = 0; g < ns.group_count(); ++g) {
    EXPECT_EQ(ns.group(g).first, ranges[g].first);
    EXPECT_EQ(ns.group(g).last, ranges[g].second);
    double hm = 0;
    for (std::uint32_t i = ranges[g].first; i < ranges[g].second; ++i)
      hm = std::max(hm, factor * h[i]);
    EXPECT_EQ(ns.group(g).h_max, hm);
  }
  const auto x = cp.vec(Field::position);
  const auto brute = sph::tree::brute_force_neighbours(x, cp.real(Field::smoothing_length), factor,
                                                       NeighbourMode::gather, Boundary::open());
  EXPECT_EQ(walk_sets(ns, x, cp.real(Field::smoothing_length), NeighbourMode::gather), brute);
}

// Density, h and the hydro forces do not depend on how the particles were grouped: bit for bit.
TEST(TreeGroupSplit, DensityAndHydroForcesAreBitwiseUnchanged) {
  sph::scene::HydroConfig hydro;  // Wendland C2, eta 1.487
  sph::scene::ArtificialViscosityConfig av;
  sph::physics::ForceConfig fc;
  fc.hydro = &hydro;
  fc.viscosity = &av;
  std::vector<double> out[2][5];
  for (int k = 0; k < 2; ++k) {
    Particles p = debris_set(4000, 600, 4);
    NeighbourSearch ns(Boundary::open(), 16, 32, k == 0 ? 0.0 : 1.5);
    sph::physics::compute_density(p, ns, hydro, 3);
    {
      const auto rho = std::as_const(p).real(Field::density);
      const auto u = std::as_const(p).real(Field::internal_energy);
      auto P = p.real(Field::pressure);
      auto c = p.real(Field::sound_speed);
      for (std::size_t i = 0; i < p.size(); ++i) {  // ideal gas, gamma 5/3
        P[i] = 2.0 / 3.0 * rho[i] * u[i];
        c[i] = std::sqrt(5.0 / 3.0 * P[i] / rho[i]);
      }
    }
    sph::physics::compute_hydro_forces(p, ns, fc);
    const Particles& cp = p;
    const auto a = cp.vec(Field::acceleration);
    for (const auto& [slot, span] :
         {std::pair{0, cp.real(Field::density)}, std::pair{1, cp.real(Field::smoothing_length)},
          std::pair{2, a.x}, std::pair{3, a.z}, std::pair{4, cp.real(Field::internal_energy_rate)}})
      out[k][slot].assign(span.begin(), span.end());
  }
  const char* names[] = {"density", "smoothing_length", "acceleration x", "acceleration z",
                         "internal_energy_rate"};
  for (int s = 0; s < 5; ++s) EXPECT_EQ(out[0][s], out[1][s]) << names[s];
}

// Gravity with kernel softening (each particle's h): split sink groups keep the tree's accuracy
// against direct summation. Tolerance: the unsplit tree's own worst error, times 1.5 (smaller
// groups accept different multipoles; the error must stay of the same size, not grow).
TEST(TreeGroupSplit, GravityKeepsTheTreeAccuracy) {
  const Particles p = debris_set(4000, 600, 5);
  const std::size_t n = p.size();
  const auto x = p.vec(Field::position);
  const auto m = p.real(Field::mass);
  const auto h = p.real(Field::smoothing_length);
  sph::gravity::GravityConfig direct;
  direct.mode = sph::gravity::GravityMode::direct;
  std::vector<double> dx(n), dy(n), dz(n), pot(n);
  sph::gravity::compute_gravity(x, m, h, direct, sph::Vec3Span{dx, dy, dz}, pot);
  double worst[2] = {0, 0};
  std::uint64_t near[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    sph::gravity::GravityConfig cfg;
    cfg.group_split_ratio = k == 0 ? 0.0 : 1.5;
    std::vector<double> ax(n), ay(n), az(n), tp(n);
    near[k] = sph::gravity::compute_gravity(x, m, h, cfg, sph::Vec3Span{ax, ay, az}, tp)
                  .near_interactions;
    for (std::size_t i = 0; i < n; ++i) {
      const double ref = std::sqrt(dx[i] * dx[i] + dy[i] * dy[i] + dz[i] * dz[i]);
      const double err =
          std::sqrt((ax[i] - dx[i]) * (ax[i] - dx[i]) + (ay[i] - dy[i]) * (ay[i] - dy[i]) +
                    (az[i] - dz[i]) * (az[i] - dz[i]));
      worst[k] = std::max(worst[k], err / ref);
    }
  }
  EXPECT_GT(worst[0], 0.0);
  EXPECT_LT(worst[0], 0.05) << "the unsplit tree itself is off";
  EXPECT_LE(worst[1], 1.5 * worst[0]) << "unsplit " << worst[0] << ", split " << worst[1];
  // The split is active: fewer near-field pairs (those within reach of some group member's
  // softening are summed directly). Measured here: 6.83e6 -> 4.29e6, worst error 0.43 % both.
  EXPECT_LT(near[1], near[0]);
}

}  // namespace
