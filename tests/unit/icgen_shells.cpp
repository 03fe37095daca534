// The stretched equal-area partition of the sphere (sph/icgen/shells.hpp; Kegerreis et al.
// 2019, sec. 2.1) and the random rotations. Bounds are stated per test, measured values in
// the comments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "sph/core/constants.hpp"
#include "sph/icgen/shells.hpp"

namespace {

using namespace sph::icgen;

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(IcgenShells, CountsAndUnitVectors) {
  for (std::size_t n = 1; n <= 3000; n += (n < 40 ? 1 : 37)) {
    const auto pts = sea_unit_sphere(n);
    ASSERT_EQ(pts.size(), n) << n;
    if (n >= 5) {
      const auto c = sea_collar_counts(n);
      EXPECT_EQ(std::accumulate(c.begin(), c.end(), std::size_t{0}), n);
    }
    Vec3 sum{0, 0, 0};
    for (const auto& p : pts) {
      EXPECT_NEAR(p[0] * p[0] + p[1] * p[1] + p[2] * p[2], 1.0, 1e-14);
      for (int k = 0; k < 3; ++k) sum[static_cast<std::size_t>(k)] += p[static_cast<std::size_t>(k)];
    }
    // The points balance: the shell's centre of mass is near its centre (a dipole of at most
    // a few points' worth; measured max |sum|/n about 0.02 at small n).
    if (n >= 2) {
      EXPECT_LT(std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) /
                    static_cast<double>(n), 0.1) << n;
    }
  }
}

// The nearest-neighbour distances are close to the equal-area spacing sqrt(4 pi / n): no close
// pairs and no holes. Bounds: 0.85 and 1.25 of the spacing (measured 0.92-1.13).
TEST(IcgenShells, IsotropicSpacing) {
  for (std::size_t n : {20u, 100u, 1000u, 4000u}) {
    const auto pts = sea_unit_sphere(n);
    const double spacing = std::sqrt(4 * sph::constants::pi / static_cast<double>(n));
    double lo = 1e9, hi = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double nn = 1e9;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) nn = std::min(nn, dist(pts[i], pts[j]));
      lo = std::min(lo, nn);
      hi = std::max(hi, nn);
    }
    std::printf("n = %zu: nearest neighbour / spacing in [%.3f, %.3f]\n", n, lo / spacing,
                hi / spacing);
    EXPECT_GT(lo / spacing, 0.85) << n;
    EXPECT_LT(hi / spacing, 1.25) << n;
  }
}

TEST(IcgenShells, RandomRotationIsProper) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 100; ++t) {
    const auto R = random_rotation(u(rng), u(rng), u(rng));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d += R[static_cast<std::size_t>(3 * i + k)] * R[static_cast<std::size_t>(3 * j + k)];
        EXPECT_NEAR(d, i == j ? 1.0 : 0.0, 1e-14);
      }
    const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                       R[2] * (R[3] * R[7] - R[4] * R[6]);
    EXPECT_NEAR(det, 1.0, 1e-14);
  }
}

}  // namespace
