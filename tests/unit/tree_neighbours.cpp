// Neighbour search (sph/tree/neighbour_search.hpp) against its brute-force O(N^2) twin.
// Tolerance: none. The tree's neighbour sets must equal the brute-force sets exactly, because
// both end in the same floating-point test (|r_ij|^2 < H^2 with minimum-image separations),
// and the tree's candidate lists are supersets by construction (box distances are lower
// bounds). Distributions: uniform, Plummer (strongly clustered: density contrast ~1e4 between
// centre and the outer particles) and two separated bodies; variable h; gather and symmetric
// modes; open and periodic boundaries; sorted, drifted (refit) and unsorted orders.
// The reference sets are the test's own all-pairs sets with its own minimum image
// (support/independent_sph.hpp: the shortest of d - L, d, d + L), not the library's
// brute_force_neighbours alone, which shares Boundary::min_image with the walk: a minimum-image
// bug there went into both sides, and the candidate lists lost the same wrapped pairs that the
// library's twin did. Walk and library twin are both compared with the test's sets. The two
// constructions give bit-identical separations (one subtraction of L, or none), so the
// comparison stays exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "support/independent_sph.hpp"

namespace {

using sph::Field;
using sph::Particles;
using sph::tree::Boundary;
using sph::tree::brute_force_neighbours;
using sph::tree::NeighbourMode;
using sph::tree::NeighbourSearch;

constexpr double pi = 3.14159265358979323846;

// The test's minimum image along axis c (not Boundary::min_image).
double own_image(const Boundary& b, double d, int c) {
  return sph::test::own_min_image(d, b.periodic[c], b.length[c]);
}

// Uniform point in the unit ball.
std::array<double, 3> in_ball(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    const double x = u(rng), y = u(rng), z = u(rng);
    if (x * x + y * y + z * z <= 1.0) return {x, y, z};
  }
}

enum class Dist { uniform, plummer, two_bodies };

// N particles with positions and variable smoothing lengths; h is scaled so that the mean
// neighbour number is roughly `ngb` (support factor 2 below), and varies by +-30 % at random.
Particles make(Dist dist, std::size_t n, double ngb, std::uint64_t seed, double box = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p(n);
  p.require(Field::position);
  p.require(Field::smoothing_length);
  auto x = p.vec(Field::position);
  auto h = p.real(Field::smoothing_length);
  const double factor = 2.0;
  for (std::size_t i = 0; i < n; ++i) {
    double number_density = 0;  // local mean density, for h
    std::array<double, 3> r{};
    switch (dist) {
      case Dist::uniform:
        r = {box * u(rng), box * u(rng), box * u(rng)};
        number_density = static_cast<double>(n) / (box * box * box);
        break;
      case Dist::plummer: {
        // Plummer (1911) sphere, scale a = 0.1 box: r = a / sqrt(X^-2/3 - 1) (Aarseth,
        // Henon & Wielen 1974), truncated at r < 0.45 box so that it fits the periodic box.
        const double a = 0.1 * box;
        double rad = 0;
        do {
          rad = a / std::sqrt(std::pow(u(rng), -2.0 / 3.0) - 1.0);
        } while (rad > 0.45 * box);
        const auto d = in_ball(rng);
        const double nd = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-300;
        for (int c = 0; c < 3; ++c) r[c] = 0.5 * box + rad * d[c] / nd;
        number_density = 3.0 * static_cast<double>(n) / (4 * pi * a * a * a) *
                         std::pow(1 + rad * rad / (a * a), -2.5);
        break;
      }
      case Dist::two_bodies: {
        // A body of radius 0.2 and one of radius 0.1 with a quarter of the particles, 0.5 apart.
        const bool second = u(rng) < 0.25;
        const double rad = second ? 0.1 : 0.2;
        const auto d = in_ball(rng);
        const std::array<double, 3> centre =
            second ? std::array<double, 3>{0.75, 0.5, 0.5} : std::array<double, 3>{0.25, 0.5, 0.5};
        for (int c = 0; c < 3; ++c) r[c] = box * (centre[c] + rad * d[c]);
        const double nb = second ? 0.25 * static_cast<double>(n) : 0.75 * static_cast<double>(n);
        number_density = nb / (4.0 / 3.0 * pi * std::pow(rad * box, 3));
        break;
      }
    }
    for (int c = 0; c < 3; ++c) x[c][i] = r[c];
    const double support = std::cbrt(3.0 * ngb / (4 * pi * number_density));
    h[i] = support / factor * (0.7 + 0.6 * u(rng));
  }
  return p;
}

// The test's own pair test: |r_ij| < H_i (gather) or max(H_i, H_j) (symmetric), with its own
// minimum image, in the same floating-point form as the library's (so results are exact).
bool own_within(const Boundary& b, sph::ConstVec3Span x, std::span<const double> h, double factor,
                NeighbourMode mode, std::size_t i, std::size_t j) {
  const double dx = own_image(b, x.x[i] - x.x[j], 0);
  const double dy = own_image(b, x.y[i] - x.y[j], 1);
  const double dz = own_image(b, x.z[i] - x.z[j], 2);
  const double hi = factor * h[i];
  const double r = mode == NeighbourMode::gather ? hi : std::max(hi, factor * h[j]);
  return dx * dx + dy * dy + dz * dz < r * r;
}

// The test's own O(N^2) sets (all pairs, own minimum image): the reference for both the walk and
// the library's brute_force_neighbours, which shares Boundary::min_image with the walk.
std::vector<std::vector<std::uint32_t>> own_brute_force(sph::ConstVec3Span x,
                                                        std::span<const double> h, double factor,
                                                        NeighbourMode mode, const Boundary& b) {
  const std::size_t n = x.x.size();
  std::vector<std::vector<std::uint32_t>> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (own_within(b, x, h, factor, mode, i, j)) out[i].push_back(static_cast<std::uint32_t>(j));
  return out;
}

// The exact neighbour sets from the group walk: the test a physics loop would do.
std::vector<std::vector<std::uint32_t>> from_walk(const NeighbourSearch& ns, sph::ConstVec3Span x,
                                                  std::span<const double> h, double factor,
                                                  NeighbourMode mode, std::size_t& violations) {
  std::vector<std::vector<std::uint32_t>> out(x.x.size());
  const Boundary& b = ns.boundary();
  std::size_t bad = 0;
  ns.for_each_group(
      mode, [&](std::uint32_t first, std::uint32_t last, std::span<const std::uint32_t> cand) {
        // Candidates are unique and ascending.
        if (!std::is_sorted(cand.begin(), cand.end()) ||
            std::adjacent_find(cand.begin(), cand.end()) != cand.end()) {
#pragma omp atomic
          ++bad;
        }
        for (std::uint32_t i = first; i < last; ++i)
          for (const std::uint32_t j : cand)
            if (own_within(b, x, h, factor, mode, i, j)) out[i].push_back(j);
      });
  violations = bad;
  return out;
}

struct Case {
  Dist dist;
  bool periodic;
  NeighbourMode mode;
};

void check_equal(const Particles& p, const Boundary& boundary, NeighbourMode mode,
                 bool refit_drift = false) {
  const double factor = 2.0;
  auto x = p.vec(Field::position);
  auto h = p.real(Field::smoothing_length);
  NeighbourSearch ns(boundary, 16);
  ns.build(x, h, factor);
  std::size_t violations = 0;
  auto tree_sets = from_walk(ns, x, h, factor, mode, violations);
  EXPECT_EQ(violations, 0u) << "candidate lists not unique/ascending";
  auto brute = brute_force_neighbours(x, h, factor, mode, boundary);
  const auto own = own_brute_force(x, h, factor, mode, boundary);
  std::size_t mismatches = 0, brute_mismatches = 0, pairs = 0;
  for (std::size_t i = 0; i < own.size(); ++i) {
    pairs += own[i].size();
    if (tree_sets[i] != own[i]) ++mismatches;
    if (brute[i] != own[i]) ++brute_mismatches;
  }
  EXPECT_EQ(mismatches, 0u) << "walk against the test's sets, of " << own.size() << " particles";
  EXPECT_EQ(brute_mismatches, 0u) << "library brute force against the test's sets";
  EXPECT_GT(pairs, 10 * brute.size());  // the sets are not trivially small
  (void)refit_drift;
}

class TreeVsBrute : public ::testing::TestWithParam<Case> {};

TEST_P(TreeVsBrute, NeighbourSetsEqualBruteForceExactly) {
  const Case c = GetParam();
  Particles p = make(c.dist, 4000, 48, 12345 + static_cast<std::uint64_t>(c.dist));
  sph::sort_by_morton(p);
  const Boundary b = c.periodic ? Boundary::periodic_box({0, 0, 0}, {1, 1, 1}) : Boundary::open();
  check_equal(p, b, c.mode);
}

INSTANTIATE_TEST_SUITE_P(AllCases, TreeVsBrute,
                         ::testing::Values(Case{Dist::uniform, false, NeighbourMode::gather},
                                           Case{Dist::uniform, false, NeighbourMode::symmetric},
                                           Case{Dist::uniform, true, NeighbourMode::gather},
                                           Case{Dist::uniform, true, NeighbourMode::symmetric},
                                           Case{Dist::plummer, false, NeighbourMode::gather},
                                           Case{Dist::plummer, false, NeighbourMode::symmetric},
                                           Case{Dist::plummer, true, NeighbourMode::gather},
                                           Case{Dist::plummer, true, NeighbourMode::symmetric},
                                           Case{Dist::two_bodies, false, NeighbourMode::gather},
                                           Case{Dist::two_bodies, false, NeighbourMode::symmetric},
                                           Case{Dist::two_bodies, true, NeighbourMode::gather},
                                           Case{Dist::two_bodies, true, NeighbourMode::symmetric}));

// Periodic with neighbours reaching across every face, edge and corner: large h in a small
// uniform set, so most pairs go through images.
TEST(TreeNeighbours, PeriodicWrapAroundWithLargeH) {
  Particles p = make(Dist::uniform, 1500, 200, 7);
  sph::sort_by_morton(p);
  check_equal(p, Boundary::periodic_box({0, 0, 0}, {1, 1, 1}), NeighbourMode::symmetric);
  check_equal(p, Boundary::periodic_box({0, 0, 0}, {1, 1, 1}), NeighbourMode::gather);
}

// Mixed boundaries (periodic in x only) and a box not at the origin.
TEST(TreeNeighbours, PeriodicOneAxisShiftedBox) {
  Particles p = make(Dist::uniform, 3000, 60, 8);
  auto x = p.vec(Field::position);
  for (std::size_t i = 0; i < p.size(); ++i) x.x[i] = 2.0 * x.x[i] - 3.0;  // box [-3, -1)
  sph::sort_by_morton(p);
  Boundary b;
  b.periodic = {true, false, false};
  b.lo = {-3.0, 0, 0};
  b.length = {2.0, 0, 0};
  check_equal(p, b, NeighbourMode::gather);
  check_equal(p, b, NeighbourMode::symmetric);
}

// Correctness does not depend on the order: an unsorted set and a drifted set (refit without
// re-sorting) give exact sets too; only efficiency changes.
TEST(TreeNeighbours, UnsortedAndRefitAreStillExact) {
  Particles p = make(Dist::plummer, 3000, 48, 9);
  check_equal(p, Boundary::open(), NeighbourMode::symmetric);  // random (unsorted) order

  sph::sort_by_morton(p);
  const double factor = 2.0;
  auto xs = p.vec(Field::position);
  auto hs = p.real(Field::smoothing_length);
  NeighbourSearch ns(Boundary::open(), 16);
  ns.build(std::as_const(p).vec(Field::position), std::as_const(p).real(Field::smoothing_length),
           factor);
  std::mt19937_64 rng(10);
  std::normal_distribution<double> g(0.0, 0.01);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int c = 0; c < 3; ++c) xs[c][i] += g(rng);
    hs[i] *= 1.1;
  }
  auto x = std::as_const(p).vec(Field::position);
  auto h = std::as_const(p).real(Field::smoothing_length);
  ns.refit(x, h, factor);
  std::size_t violations = 0;
  const auto walk = from_walk(ns, x, h, factor, NeighbourMode::gather, violations);
  const auto brute = brute_force_neighbours(x, h, factor, NeighbourMode::gather, Boundary::open());
  EXPECT_EQ(walk, brute);
  // update_support alone (h changed, positions not)
  for (auto& v : hs) v *= 0.8;
  ns.update_support(h, factor);
  const auto walk2 = from_walk(ns, x, h, factor, NeighbourMode::symmetric, violations);
  EXPECT_EQ(walk2,
            brute_force_neighbours(x, h, factor, NeighbourMode::symmetric, Boundary::open()));
}

TEST(TreeNeighbours, NeighboursOfPointMatchesBruteForce) {
  for (const bool periodic : {false, true}) {
    Particles p = make(Dist::two_bodies, 3000, 48, 11);
    sph::sort_by_morton(p);
    const Boundary b = periodic ? Boundary::periodic_box({0, 0, 0}, {1, 1, 1}) : Boundary::open();
    auto x = std::as_const(p).vec(Field::position);
    NeighbourSearch ns(b);
    ns.build(x, std::as_const(p).real(Field::smoothing_length), 2.0);
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int t = 0; t < 200; ++t) {
      const std::array<double, 3> q{u(rng), u(rng), u(rng)};
      const double radius = 0.02 + 0.2 * u(rng);
      std::vector<std::uint32_t> expect;
      for (std::uint32_t j = 0; j < p.size(); ++j) {
        const double dx = own_image(b, q[0] - x.x[j], 0), dy = own_image(b, q[1] - x.y[j], 1),
                     dz = own_image(b, q[2] - x.z[j], 2);
        if (dx * dx + dy * dy + dz * dz < radius * radius) expect.push_back(j);
      }
      EXPECT_EQ(ns.neighbours_of(q, radius), expect) << "periodic " << periodic;
    }
  }
}

TEST(TreeNeighbours, PeriodicRequiresHBelowHalfBoxAndWrappedPositions) {
  Particles p = make(Dist::uniform, 500, 48, 13);
  auto h = p.real(Field::smoothing_length);
  h[17] = 0.26;  // H = 2 h = 0.52 >= L/2
  NeighbourSearch ns(Boundary::periodic_box({0, 0, 0}, {1, 1, 1}));
  try {
    ns.build(std::as_const(p).vec(Field::position), std::as_const(p).real(Field::smoothing_length),
             2.0);
    FAIL() << "expected InputError";
  } catch (const sph::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 17"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("L/2"), std::string::npos) << e.what();
  }
  h[17] = 0.01;
  p.vec(Field::position).y[5] = 1.5;
  EXPECT_THROW(ns.build(std::as_const(p).vec(Field::position),
                        std::as_const(p).real(Field::smoothing_length), 2.0),
               sph::InputError);
}

TEST(TreeNeighbours, EmptyAndTinySets) {
  for (const std::size_t n : {0u, 1u, 2u, 17u}) {
    Particles p = make(Dist::uniform, n, 48, 14);
    auto x = std::as_const(p).vec(Field::position);
    auto h = std::as_const(p).real(Field::smoothing_length);
    NeighbourSearch ns;
    ns.build(x, h, 2.0);
    std::size_t groups = 0, violations = 0;
    ns.for_each_group(NeighbourMode::gather,
                      [&](std::uint32_t, std::uint32_t, std::span<const std::uint32_t>) {
#pragma omp atomic
                        ++groups;
                      });
    EXPECT_EQ(groups, ns.group_count());
    EXPECT_EQ(from_walk(ns, x, h, 2.0, NeighbourMode::gather, violations),
              brute_force_neighbours(x, h, 2.0, NeighbourMode::gather, Boundary::open()));
  }
}

TEST(TreeNeighbours, ExceptionInFunctorIsRethrown) {
  Particles p = make(Dist::uniform, 2000, 48, 15);
  sph::sort_by_morton(p);
  NeighbourSearch ns;
  ns.build(std::as_const(p).vec(Field::position), std::as_const(p).real(Field::smoothing_length),
           2.0);
  EXPECT_THROW(ns.for_each_group(NeighbourMode::gather,
                                 [](std::uint32_t first, std::uint32_t, auto) {
                                   if (first > 1000) throw std::runtime_error("stop");
                                 }),
               std::runtime_error);
}

// Leaves hold contiguous ranges that partition the particles, at most leaf_size each.
TEST(TreeNeighbours, LeavesPartitionTheParticles) {
  Particles p = make(Dist::plummer, 5000, 48, 16);
  sph::sort_by_morton(p);
  sph::tree::Octree t;
  t.build(std::as_const(p).vec(Field::position), std::as_const(p).real(Field::smoothing_length),
          2.0, 16);
  EXPECT_TRUE(t.was_sorted());
  std::uint32_t next = 0;
  for (const auto l : t.leaves()) {
    const auto& nd = t.nodes()[l];
    EXPECT_EQ(nd.first, next);
    EXPECT_LE(nd.count(), 16u);
    next = nd.last;
  }
  EXPECT_EQ(next, p.size());
}

}  // namespace
