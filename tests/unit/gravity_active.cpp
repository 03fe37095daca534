// Individual time steps (issue 20) compute gravity for the active particles only: with an
// active mask, an active sink's acceleration and potential must be bit for bit those of the
// call for all particles (the walk is the group's, and each sink sums its own list in a fixed
// order), and an inactive particle's must not be touched. Checked for the tree (geometric and
// relative opening, with and without the grad-h softening terms) and for direct summation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "sph/gravity/gravity.hpp"

namespace {

using sph::gravity::GravityConfig;
using sph::gravity::GravityMode;

struct Cloud {
  std::vector<double> x, y, z, m, h, omega, rho, ax0, ay0, az0;
};

Cloud cloud(std::size_t n, std::uint64_t seed) {
  Cloud c;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  for (std::size_t i = 0; i < n; ++i) {
    // Two clumps of different size, so that groups mix near and far interactions.
    const double s = i % 3 == 0 ? 0.3 : 1.0, off = i % 3 == 0 ? 3.0 : 0.0;
    c.x.push_back(off + s * g(rng));
    c.y.push_back(s * g(rng));
    c.z.push_back(s * g(rng));
    c.m.push_back(u(rng) / static_cast<double>(n));
    c.h.push_back(0.1 * s * u(rng));
    c.omega.push_back(0.9 + 0.2 * u(rng));
    c.rho.push_back(10.0 * u(rng));
    c.ax0.push_back(g(rng));
    c.ay0.push_back(g(rng));
    c.az0.push_back(g(rng));
  }
  return c;
}

void expect_subset_equals_all(const GravityConfig& cfg, bool grad_h, bool previous) {
  const std::size_t n = 3000;
  Cloud c = cloud(n, 7);
  std::vector<std::uint8_t> active(n);
  std::mt19937_64 rng(11);
  for (auto& a : active) a = rng() % 4 == 0 ? 1 : 0;
  sph::gravity::GradHTerms gh;
  if (grad_h) {
    gh.omega = c.omega;
    gh.density = c.rho;
  }
  const sph::ConstVec3Span x{c.x, c.y, c.z};
  const sph::ConstVec3Span prev =
      previous ? sph::ConstVec3Span{c.ax0, c.ay0, c.az0} : sph::ConstVec3Span{};
  std::vector<double> ax(n), ay(n), az(n), pot(n);
  sph::gravity::compute_gravity(x, c.m, c.h, cfg, sph::Vec3Span{ax, ay, az}, pot, prev, gh);
  constexpr double sentinel = -12345.0;
  std::vector<double> bx(n, sentinel), by(n, sentinel), bz(n, sentinel), bpot(n, sentinel);
  sph::gravity::compute_gravity(x, c.m, c.h, cfg, sph::Vec3Span{bx, by, bz}, bpot, prev, gh,
                                nullptr, active);
  for (std::size_t i = 0; i < n; ++i) {
    const bool on = active[i] != 0;
    ASSERT_EQ(bx[i], on ? ax[i] : sentinel) << i;
    ASSERT_EQ(by[i], on ? ay[i] : sentinel) << i;
    ASSERT_EQ(bz[i], on ? az[i] : sentinel) << i;
    ASSERT_EQ(bpot[i], on ? pot[i] : sentinel) << i;
  }
}

TEST(GravityActive, TreeSubsetEqualsTheCallForAllBitForBit) {
  GravityConfig cfg;  // tree, theta 0.5, Wendland C2 kernel softening
  expect_subset_equals_all(cfg, false, false);
  expect_subset_equals_all(cfg, true, false);
  cfg.relative_alpha = 0.005;
  expect_subset_equals_all(cfg, true, true);
}

TEST(GravityActive, FmmSubsetEqualsTheCallForAllBitForBit) {
  GravityConfig cfg;
  cfg.mode = GravityMode::fmm;
  expect_subset_equals_all(cfg, false, false);
  expect_subset_equals_all(cfg, true, false);
}

TEST(GravityActive, DirectSubsetEqualsTheCallForAllBitForBit) {
  GravityConfig cfg;
  cfg.mode = GravityMode::direct;
  expect_subset_equals_all(cfg, true, false);
}

}  // namespace
