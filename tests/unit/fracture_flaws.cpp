// Explicit Weibull flaws (sph/physics/fracture/flaws.hpp, Benz & Asphaug 1995 sec. 3.3) and the
// pure damage blocks (sph/physics/fracture/damage.hpp, Grady & Kipp 1980, BA94, BA95), issue 21.
//
// Tolerances, with their reasons:
// - Thresholds are bit-exact (EXPECT_EQ): the test evaluates (j / (k V))^(1/m) with the same
//   operations in the same order as the library (V summed in particle order).
// - Flaw totals: ceil(N ln N) random flaws plus one for each particle they left bare; the
//   number left bare is ~Poisson(N e^-ln N = 1), so the total lies in [ceil(N ln N),
//   ceil(N ln N) + 20] for all but ~1e-19 of seeds: 9.1 N for N = 9000, inside the issue's
//   8 N..11 N. (Drawing until the last particle has a flaw, the coupon collector's time, gave
//   9.1 N to 16.4 N over 300 seeds.)
// - Volume weighting: given T flaws, the number on the large particles is binomial(T, p), p their
//   share of the volume; 5 standard deviations (two-sided probability 6e-7).
// - 1e-14 relative where library and test evaluate one closed formula in a different order
//   (<= 10 roundings each side); the eigenvalue closed form against Eigen's iterative solver
//   1e-13 of the largest |eigenvalue| (measured worst 8e-15 for distinct eigenvalues).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/physics/fracture/damage.hpp"
#include "sph/physics/fracture/flaws.hpp"

namespace {

using namespace sph::physics::fracture;

// Basalt, Benz & Asphaug (1999, Icarus 142, 5, Table II): k = 4e29 cm^-3 = 4e35 m^-3, m = 9
// (fitted to the Nakamura & Fujiwara 1991 experiments; miluphcuda's basalt.fragmentation.cfg).
constexpr double k_basalt = 4e35;
constexpr double m_basalt = 9.0;
// Basalt elastic constants of BA99 Table II (K = A = 26.7 GPa, G = 22.7 GPa, rho = 2700).
constexpr double K_basalt = 26.7e9, G_basalt = 22.7e9, rho_basalt = 2700.0;

double eps_j(std::int64_t j, double k, double V, double m) {
  return std::pow(static_cast<double>(j) / (k * V), 1.0 / m);
}

void expect_valid(const Flaws& f, std::size_t n) {
  ASSERT_EQ(f.count.size(), n);
  const auto off = flaw_offsets(f.count);
  ASSERT_EQ(off.back(), f.thresholds.size());
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_GE(f.count[i], 1) << "particle " << i << " has no flaw";
    for (std::size_t a = off[i] + 1; a < off[i + 1]; ++a)
      ASSERT_LT(f.thresholds[a - 1], f.thresholds[a]) << "particle " << i << " not ascending";
  }
}

TEST(FractureFlaws, OffsetsArePrefixSums) {
  const std::vector<std::int64_t> count{2, 0, 3, 1};
  EXPECT_EQ(flaw_offsets(count), (std::vector<std::size_t>{0, 2, 2, 5, 6}));
  EXPECT_EQ(flaw_offsets({}), (std::vector<std::size_t>{0}));
  const std::vector<std::int64_t> bad{1, -1};
  EXPECT_THROW(flaw_offsets(bad), sph::InputError);
}

TEST(FractureFlaws, UnitIntervalMapping) {
  EXPECT_EQ(unit_interval(0), 0.0);
  EXPECT_EQ(unit_interval(std::uint64_t{1} << 11), 0x1.0p-53);
  EXPECT_EQ(unit_interval(~std::uint64_t{0}), 1.0 - 0x1.0p-53);  // below 1
  EXPECT_EQ(unit_interval(std::uint64_t{1} << 63), 0.5);
}

TEST(FractureFlaws, GeneratorSequenceIsTheStandardOne) {
  // The C++ standard fixes mt19937_64's 10000th output for the default seed
  // ([rand.predef]): the seeding is the same on every compiler.
  std::mt19937_64 g;
  g.discard(9999);
  EXPECT_EQ(g(), 9981545732273789042ull);
}

TEST(FractureFlaws, BasaltBodyOfEqualParticles) {
  const std::size_t N = 9000;
  const std::vector<double> volume(N, 0.5);  // m^3: a 4500 m^3 body (r ~ 10 m)
  const double V = std::accumulate(volume.begin(), volume.end(), 0.0);
  const Flaws f = seed_flaws(volume, k_basalt, m_basalt, 12345);
  expect_valid(f, N);
  EXPECT_EQ(f.seed, 12345u);
  const auto total = static_cast<std::int64_t>(f.thresholds.size());
  const double lnN = std::log(static_cast<double>(N));
  EXPECT_GE(total, static_cast<std::int64_t>(std::ceil(N * lnN)));
  EXPECT_LE(total, static_cast<std::int64_t>(std::ceil(N * lnN)) + 20);
  EXPECT_GE(total, static_cast<std::int64_t>(8 * N));
  EXPECT_LE(total, static_cast<std::int64_t>(11 * N));
  // The flaws as a set are eps_j, j = 1..total (BA95): the weakest (1/(kV))^(1/m), the
  // strongest (total/(kV))^(1/m), each exactly once.
  std::vector<double> all = f.thresholds;
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all.front(), std::pow(1.0 / (k_basalt * V), 1.0 / m_basalt));
  for (std::int64_t j = 1; j <= total; ++j)
    ASSERT_EQ(all[static_cast<std::size_t>(j - 1)], eps_j(j, k_basalt, V, m_basalt)) << j;
  // For scale: the weakest flaw of this 4500 m^3 basalt body activates at eps = 4.35e-5, a
  // tension of 2.3 MPa at E = 53 GPa.
  EXPECT_NEAR(all.front(), 4.35e-5, 0.01e-5);
}

TEST(FractureFlaws, SameSeedSameFlawsOtherSeedOthers) {
  const std::vector<double> volume(2000, 1.0);
  const Flaws a = seed_flaws(volume, k_basalt, m_basalt, 7);
  const Flaws b = seed_flaws(volume, k_basalt, m_basalt, 7);
  const Flaws c = seed_flaws(volume, k_basalt, m_basalt, 8);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.thresholds, b.thresholds);
  EXPECT_NE(a.count, c.count);
  expect_valid(c, volume.size());
}

TEST(FractureFlaws, FixedSeedGivesFixedParticles) {
  // The particle of each flaw depends only on mt19937_64 (standard) and our own mapping, so
  // these counts are the same with any compiler and library. They were checked against an
  // independent Python transcription of mt19937_64 (from the standard's definition) and the
  // same mapping; a change here changes every seeded body.
  const std::vector<double> volume(8, 1.0);
  const Flaws f = seed_flaws(volume, 1.0, 2.0, 2024);
  EXPECT_EQ(f.count, (std::vector<std::int64_t>{2, 3, 3, 1, 5, 1, 1, 2}));
}

TEST(FractureFlaws, LargerParticlesGetFlawsInProportionToVolume) {
  // Half the particles have twice the volume: they hold p = 2/3 of it, so of T flaws a
  // binomial(T, 2/3) number, about twice as many per particle as the small ones.
  const std::size_t N = 9000;
  std::vector<double> volume(N, 1.0);
  std::fill(volume.begin(), volume.begin() + N / 2, 2.0);
  const Flaws f = seed_flaws(volume, k_basalt, m_basalt, 99);
  expect_valid(f, N);
  const double T = static_cast<double>(f.thresholds.size());
  const double large = std::accumulate(f.count.begin(), f.count.begin() + N / 2, 0.0);
  const double p = 2.0 / 3.0;
  EXPECT_NEAR(large, p * T, 5.0 * std::sqrt(T * p * (1 - p)));
  const double ratio = (large / (N / 2)) / ((T - large) / (N / 2));
  EXPECT_GT(ratio, 1.8);
  EXPECT_LT(ratio, 2.2);
}

TEST(FractureFlaws, OneParticleAndBadInput) {
  const std::vector<double> one{2.0};
  const Flaws f = seed_flaws(one, 3.0, 4.0, 1);
  ASSERT_EQ(f.count, (std::vector<std::int64_t>{1}));  // N ln N = 0: one flaw, eps_1
  EXPECT_EQ(f.thresholds[0], std::pow(1.0 / (3.0 * 2.0), 1.0 / 4.0));

  const std::vector<double> v(10, 1.0);
  EXPECT_THROW(seed_flaws(v, 0.0, 9.0, 1), sph::InputError);
  EXPECT_THROW(seed_flaws(v, -1.0, 9.0, 1), sph::InputError);
  EXPECT_THROW(seed_flaws(v, 1e35, 0.0, 1), sph::InputError);
  EXPECT_THROW(seed_flaws(v, 1e35, std::numeric_limits<double>::quiet_NaN(), 1), sph::InputError);
  EXPECT_THROW(seed_flaws({}, 1e35, 9.0, 1), sph::InputError);
  std::vector<double> zero = v;
  zero[3] = 0.0;
  EXPECT_THROW(seed_flaws(zero, 1e35, 9.0, 1), sph::InputError);
  std::vector<double> lost = v;
  lost[5] = 1e-30;  // vanishes in the running sum: it could never be drawn
  EXPECT_THROW(seed_flaws(lost, 1e35, 9.0, 1), sph::InputError);
}

// ---- damage.hpp ------------------------------------------------------------------------------

TEST(FractureDamage, YoungModulusAgreesWithPoissonForm) {
  // E = 2 G (1 + nu) with nu = (3K - 2G) / (2 (3K + G)): another route to the same E.
  const double nu = (3 * K_basalt - 2 * G_basalt) / (2 * (3 * K_basalt + G_basalt));
  const double E = young_modulus(K_basalt, G_basalt);
  EXPECT_NEAR(E, 2 * G_basalt * (1 + nu), 1e-14 * E);
  EXPECT_NEAR(E, 53.0623540856e9, 1e-9 * E);  // the worked number for basalt
}

/// A random rotation: a normalised Gaussian quaternion (uniform on SO(3)).
Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  const double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

TEST(FractureDamage, UniaxialTensionStrain) {
  // Uniaxial tension sigma0 along x: P = -sigma0/3, S = diag(2, -1, -1) sigma0/3, so
  // -P I + S = diag(sigma0, 0, 0) and eps = sigma0 / ((1 - D) E). Rotated at random: the
  // principal value is the same (1e-14 relative: rotation rounding, closed form 1e-15).
  const double sigma0 = 1.0e7, E = young_modulus(K_basalt, G_basalt);
  const double P = -sigma0 / 3.0;
  const Eigen::Matrix3d S = Eigen::Vector3d(2.0, -1.0, -1.0).asDiagonal() * (sigma0 / 3.0);
  const Eigen::Matrix3d stress = -P * Eigen::Matrix3d::Identity() + S;
  for (const double D : {0.0, 0.5}) {
    const double want = sigma0 / ((1.0 - D) * E);
    EXPECT_NEAR(local_tensile_strain(stress, E, D), want, 1e-14 * want);
  }
  std::mt19937_64 rng(31);
  for (int t = 0; t < 100; ++t) {
    const Eigen::Matrix3d R = random_rotation(rng);
    const Eigen::Matrix3d rotated = R * stress * R.transpose();
    EXPECT_NEAR(local_tensile_strain(rotated, E, 0.0), sigma0 / E, 1e-14 * sigma0 / E);
  }
  // Fully damaged rock carries no tension: every flaw is active.
  EXPECT_EQ(local_tensile_strain(stress, E, 1.0), std::numeric_limits<double>::infinity());
}

TEST(FractureDamage, CompressionGivesNoStrain) {
  const double E = young_modulus(K_basalt, G_basalt);
  // Pure pressure, and pressure with a deviator whose principal values stay compressive.
  const Eigen::Matrix3d pressure = -1.0e8 * Eigen::Matrix3d::Identity();
  EXPECT_EQ(local_tensile_strain(pressure, E, 0.0), 0.0);
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  S(0, 1) = S(1, 0) = 5.0e7;  // principal values of sigma: -1e8 +- 5e7, -1e8
  EXPECT_EQ(local_tensile_strain(pressure + S, E, 0.3), 0.0);
  EXPECT_EQ(local_tensile_strain(pressure, E, 1.0), 0.0);  // even when fully damaged
  // The same shear under tension P = -3e7: sigma_max = 3e7 + 5e7 (1e-14, rounding).
  const Eigen::Matrix3d pulled = 3.0e7 * Eigen::Matrix3d::Identity() + S;
  EXPECT_NEAR(local_tensile_strain(pulled, E, 0.0), 8.0e7 / E, 1e-14 * 8.0e7 / E);
}

TEST(FractureDamage, ClosedFormLargestEigenvalueAgreesWithEigen) {
  std::mt19937_64 rng(32);
  std::normal_distribution<double> g(0.0, 1.0e8);
  for (int t = 0; t < 2000; ++t) {
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A.data()[i] = g(rng);
    A = (0.5 * (A + A.transpose())).eval();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A, Eigen::EigenvaluesOnly);
    const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_NEAR(max_eigenvalue_symmetric(A), es.eigenvalues()(2), 1e-13 * scale);
  }
  // Diagonal: read off exactly.
  EXPECT_EQ(max_eigenvalue_symmetric(Eigen::Vector3d(-3.0, 7.0, 2.0).asDiagonal()), 7.0);
}

TEST(FractureDamage, ActiveFlawsCountsThresholdsAtOrBelowTheStrain) {
  const std::vector<double> t{1e-4, 2e-4, 3e-4};
  EXPECT_EQ(active_flaws(t, 0.0), 0);
  EXPECT_EQ(active_flaws(t, 0.99e-4), 0);
  EXPECT_EQ(active_flaws(t, 1e-4), 1);  // at the threshold: active
  EXPECT_EQ(active_flaws(t, 2.5e-4), 2);
  EXPECT_EQ(active_flaws(t, 1.0), 3);
  EXPECT_EQ(active_flaws(t, std::numeric_limits<double>::infinity()), 3);
  EXPECT_EQ(active_flaws({}, 1.0), 0);
}

TEST(FractureDamage, DamageRateOnAWorkedNumber) {
  // Basalt: c_L = sqrt((K + 4/3 G) / rho) = 4593.34 m/s, c_g = 0.4 c_L = 1837.34 m/s; three
  // active flaws over a 2 m support: d(D^(1/3))/dt = 3 c_g / 2 m = 2756.00 1/s.
  const double c_L = std::sqrt((K_basalt + 4.0 / 3.0 * G_basalt) / rho_basalt);
  const double c_g = crack_speed(c_L);
  EXPECT_NEAR(c_g, 1837.3356985, 1e-6);
  const double rate = damage_cuberoot_rate(3, c_g, 2.0);
  EXPECT_NEAR(rate, 3 * 0.4 * c_L / 2.0, 1e-14 * rate);
  EXPECT_NEAR(rate, 2756.0035478, 1e-6);
  EXPECT_EQ(damage_cuberoot_rate(0, c_g, 2.0), 0.0);
  // Linear in the number of active flaws (the explicit-flaw form of BA95).
  EXPECT_NEAR(damage_cuberoot_rate(6, c_g, 2.0), 2 * rate, 1e-14 * rate);
}

TEST(FractureDamage, DamageCapIsTheActiveFraction) {
  EXPECT_EQ(damage_cap(0, 10), 0.0);
  EXPECT_EQ(damage_cap(3, 10), 0.3);
  EXPECT_EQ(damage_cap(10, 10), 1.0);
  EXPECT_EQ(damage_cap(12, 10), 1.0);  // never above 1
  EXPECT_EQ(damage_cap(5, 0), 0.0);    // no flaws: no damage
  // As a cap on the integrated D^(1/3): (n_act / n_tot)^(1/3) (BA95, Schaefer et al. 2016).
  // 4e-16: two ulps at 0.67; glibc's cbrt is within one, the compiler's constant fold of
  // cbrt(0.3) is correctly rounded (they differ by one ulp at -O1).
  EXPECT_NEAR(std::cbrt(damage_cap(3, 10)), std::cbrt(0.3), 4e-16);
}

}  // namespace
