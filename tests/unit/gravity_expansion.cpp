// The Cartesian expansion algebra of the fast multipole method (sph/gravity/expansion.hpp)
// against truth:
//  - the Taylor coefficients a_n of 1/r against their closed forms (derivatives of 1/r by
//    hand: a_(2,0,0) = (3x^2/r^5 - 1/r^3)/2, a_(1,1,1) = -15xyz/r^7,
//    a_(3,0,0) = -5/2 x^3/r^7 + 3/2 x/r^5), to 1e-14 relative (round-off of a few operations);
//  - the Taylor series sum_n a_n(r) s^n of order P against the Legendre expansion of
//    1/|r+s| truncated at degree P, to 1e-13 relative (they are the same polynomial);
//  - the shifts are exact re-expansions of polynomials: moments shifted by M2M equal the
//    moments taken directly about the new centre, and a local expansion shifted by L2L gives
//    the same value at every point, both to 1e-12 relative;
//  - M2L then L2P of a cluster of point masses against direct summation at well-separated
//    points, with the error falling with the order.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "sph/gravity/expansion.hpp"

namespace {

using namespace sph::gravity::expansion;

template <int P>
double series(double rx, double ry, double rz, double sx, double sy, double sz) {
  Coefficients<P> a, sp;
  inverse_distance_coefficients<P>(rx, ry, rz, a);
  powers<P>(sx, sy, sz, sp);
  double s = 0;
  for (int k = 0; k < size_of(P); ++k) s += a[k] * sp[k];
  return s;
}

TEST(GravityExpansion, CoefficientsMatchTheDerivativesOfInverseDistance) {
  Coefficients<4> a;
  const double x = 0.3, y = -0.7, z = 1.1, r = std::sqrt(x * x + y * y + z * z);
  inverse_distance_coefficients<4>(x, y, z, a);
  auto at = [&](int i, int j, int k) { return a[index_of<4>(i, j, k)]; };
  auto near = [](double got, double want) { EXPECT_NEAR(got, want, 1e-14 * std::abs(want)); };
  near(at(0, 0, 0), 1 / r);
  near(at(1, 0, 0), -x / std::pow(r, 3));
  near(at(2, 0, 0), 0.5 * (3 * x * x / std::pow(r, 5) - 1 / std::pow(r, 3)));
  near(at(0, 1, 1), 3 * y * z / std::pow(r, 5));
  near(at(1, 1, 1), -15 * x * y * z / std::pow(r, 7));
  near(at(3, 0, 0), -2.5 * std::pow(x, 3) / std::pow(r, 7) + 1.5 * x / std::pow(r, 5));
  // Laplace: the traces vanish, a_(2,0,0) + a_(0,2,0) + a_(0,0,2) = 0 (to round-off).
  EXPECT_NEAR(at(2, 0, 0) + at(0, 2, 0) + at(0, 0, 2), 0.0, 1e-15 / std::pow(r, 3));
}

// The degree-n part of the Cartesian series is the n-th term of the Legendre expansion
// 1/|r + s| = (1/r) sum_n (-|s|/r)^n P_n(cos gamma), gamma the angle between r and s: the
// truncated series must equal the truncated Legendre sum to round-off, for every order.
template <int P>
void expect_legendre_partial_sum() {
  std::mt19937_64 rng(P);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double rx = u(rng), ry = u(rng), rz = u(rng);
    const double r = std::sqrt(rx * rx + ry * ry + rz * rz);
    double sx = u(rng), sy = u(rng), sz = u(rng);
    const double scale = 0.6 * r * std::abs(u(rng)) / std::sqrt(sx * sx + sy * sy + sz * sz);
    sx *= scale, sy *= scale, sz *= scale;
    const double s = std::sqrt(sx * sx + sy * sy + sz * sz);
    const double cos_gamma = (rx * sx + ry * sy + rz * sz) / (r * s);
    double legendre = 0;
    for (int n = 0; n <= P; ++n)
      legendre += std::pow(-s / r, n) * std::legendre(static_cast<unsigned>(n), cos_gamma) / r;
    EXPECT_NEAR(series<P>(rx, ry, rz, sx, sy, sz), legendre, 1e-13 * std::abs(legendre))
        << "order " << P << ", trial " << trial;
  }
}

TEST(GravityExpansion, TaylorSeriesIsTheLegendreExpansion) {
  expect_legendre_partial_sum<1>();
  expect_legendre_partial_sum<2>();
  expect_legendre_partial_sum<3>();
  expect_legendre_partial_sum<4>();
  expect_legendre_partial_sum<5>();
  expect_legendre_partial_sum<6>();
}

TEST(GravityExpansion, ShiftsAreExactReexpansions) {
  constexpr int P = 4;
  constexpr int N = size_of(P);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // M2M: moments of 10 points about c1, shifted to c2, against moments about c2.
  const double c1[3] = {0.1, -0.2, 0.05}, c2[3] = {-0.3, 0.4, 0.2};
  Coefficients<P> m1{}, m2{}, shifted{}, pw, dp;
  for (int j = 0; j < 10; ++j) {
    const double x = u(rng), y = u(rng), z = u(rng), m = 0.5 + 0.5 * u(rng);
    powers<P>(x - c1[0], y - c1[1], z - c1[2], pw);
    for (int k = 0; k < N; ++k) m1[k] += m * pw[k];
    powers<P>(x - c2[0], y - c2[1], z - c2[2], pw);
    for (int k = 0; k < N; ++k) m2[k] += m * pw[k];
  }
  powers<P>(c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2], dp);
  shift_multipole<P>(m1, dp, shifted);
  // Exact only up to degree P for both: the moments of degree <= P are all kept.
  for (int k = 0; k < N; ++k) EXPECT_NEAR(shifted[k], m2[k], 1e-12 * (1 + std::abs(m2[k])));

  // L2L: a random polynomial about c1, re-expanded about c2, has the same values.
  Coefficients<P> L1, L2{}, sp;
  for (auto& v : L1) v = u(rng);
  powers<P>(c2[0] - c1[0], c2[1] - c1[1], c2[2] - c1[2], dp);
  shift_local<P>(L1, dp, L2);
  for (int j = 0; j < 20; ++j) {
    const double x = u(rng), y = u(rng), z = u(rng);
    double v1 = 0, v2 = 0;
    powers<P>(x - c1[0], y - c1[1], z - c1[2], sp);
    for (int k = 0; k < N; ++k) v1 += L1[k] * sp[k];
    powers<P>(x - c2[0], y - c2[1], z - c2[2], sp);
    for (int k = 0; k < N; ++k) v2 += L2[k] * sp[k];
    EXPECT_NEAR(v2, v1, 1e-12 * (1 + std::abs(v1)));
  }
}

// A cluster of radius 0.2 at the origin seen by points within 0.2 of (1.2, 0.3, -0.4):
// theta = (0.2 + 0.2) / 1.3 ~ 0.3. Potential and field by M2L + L2P against direct.
template <int P>
std::array<double, 2> cluster_error() {
  constexpr int N = size_of(P);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::array<double, 4>> src;
  double M = 0, cm[3] = {0, 0, 0};
  for (int j = 0; j < 30; ++j) {
    std::array<double, 4> s{0.2 * u(rng) / 1.8, 0.2 * u(rng) / 1.8, 0.2 * u(rng) / 1.8,
                            0.5 + 0.5 * u(rng)};
    src.push_back(s);
    M += s[3];
    for (int c = 0; c < 3; ++c) cm[c] += s[3] * s[c];
  }
  for (double& c : cm) c /= M;
  Coefficients<P> mom{}, pw, a, L{};
  for (const auto& s : src) {
    powers<P>(s[0] - cm[0], s[1] - cm[1], s[2] - cm[2], pw);
    for (int k = 0; k < N; ++k) mom[k] += s[3] * pw[k];
  }
  const double ca[3] = {1.2, 0.3, -0.4};
  inverse_distance_coefficients<P>(ca[0] - cm[0], ca[1] - cm[1], ca[2] - cm[2], a);
  multipole_to_local<P>(mom, a, L);
  double worst_phi = 0, worst_g = 0;
  for (int i = 0; i < 20; ++i) {
    const double x[3] = {ca[0] + 0.2 * u(rng) / 1.8, ca[1] + 0.2 * u(rng) / 1.8,
                         ca[2] + 0.2 * u(rng) / 1.8};
    double phi = 0, g[3] = {0, 0, 0};
    for (const auto& s : src) {
      const double d[3] = {x[0] - s[0], x[1] - s[1], x[2] - s[2]};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      phi += s[3] / r;
      for (int c = 0; c < 3; ++c) g[c] -= s[3] * d[c] / (r * r * r);
    }
    powers<P>(x[0] - ca[0], x[1] - ca[1], x[2] - ca[2], pw);
    double e_phi, e_g[3];
    evaluate_local<P>(L, pw, e_phi, e_g);
    worst_phi = std::max(worst_phi, std::abs(e_phi - phi) / phi);
    const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    const double ge =
        std::sqrt((e_g[0] - g[0]) * (e_g[0] - g[0]) + (e_g[1] - g[1]) * (e_g[1] - g[1]) +
                  (e_g[2] - g[2]) * (e_g[2] - g[2]));
    worst_g = std::max(worst_g, ge / gn);
  }
  return {worst_phi, worst_g};
}

TEST(GravityExpansion, CellCellFieldConvergesWithOrder) {
  const std::array<std::array<double, 2>, 6> e{cluster_error<1>(), cluster_error<2>(),
                                               cluster_error<3>(), cluster_error<4>(),
                                               cluster_error<5>(), cluster_error<6>()};
  for (int p = 0; p < 6; ++p)
    std::printf("order %d: worst relative error potential %.2e, field %.2e\n", p + 1, e[p][0],
                e[p][1]);
  // At theta ~ 0.3 each order gains at least a factor 2 (theta^-1 ~ 3 in the bound) from
  // order 2 on (order 1 and 2 share the monopole-only potential when the dipole vanishes).
  for (int p = 2; p < 6; ++p) {
    EXPECT_LT(e[p][0], 0.5 * e[p - 1][0]) << "potential, order " << p + 1;
    EXPECT_LT(e[p][1], 0.5 * e[p - 1][1]) << "field, order " << p + 1;
  }
  // The error estimate of an order-P expansion, theta^P (Dehnen 2002, sec. 2.3).
  EXPECT_LT(e[5][1], std::pow(0.3, 6));
}

}  // namespace
