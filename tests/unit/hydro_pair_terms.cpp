// The pure pair terms of the hydro loops (sph/physics/hydro/pair_terms.hpp, interface.hpp,
// tree/boundary.hpp's wrap_separation), each against an evaluation written here from the
// published formula (issue 19, "Pair terms tested alone").
//
// Tolerance: 1e-14 relative wherever test and library evaluate the same closed formula. Each
// side takes at most ~10 rounded operations (relative error <= 10 * 2^-53 ~ 1.1e-15 each), and
// the two may order them differently, so they agree to ~2e-15; 1e-14 leaves a factor 5 and is
// far below any change of a constant or a term (a changed constant or a lost term moves these
// values by >= 1e-3). Exact (EXPECT_EQ) where the formula has only selects (the minimum image, zero
// branches).
//
// The pair means that the force loop passes in (h_ij, c_ij, rho_ij, the mean Balsara factor)
// are checked by the brute-force twin of the loop (hydro_loops_brute_force.cpp): here
// monaghan_viscosity receives h_ij as an argument, so a loop passing h_i for h_ij fails there.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "sph/physics/hydro/interface.hpp"
#include "sph/physics/hydro/pair_terms.hpp"
#include "sph/tree/boundary.hpp"
#include "support/independent_sph.hpp"

namespace {

using namespace sph::physics;
using sph::test::balsara_formula;
using sph::test::conductivity_formula;
using sph::test::monaghan_formula;
using sph::test::signal_formula;

constexpr double rel_tol = 1e-14;

void expect_rel(double got, double want, const char* what) {
  EXPECT_LE(std::abs(got - want), rel_tol * std::abs(want))
      << what << ": got " << got << " want " << want;
}

// Each formula, with its paper and equation, is written out in support/independent_sph.hpp.

// ---- Balsara switch (Balsara 1995) ----------------------------------------------------------
TEST(PairTerms, BalsaraMatchesFormula) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 1000; ++t) {
    const double div = u(rng), curl = std::abs(u(rng)), c = 1 + std::abs(u(rng));
    const double h = 0.01 + std::abs(u(rng));
    expect_rel(balsara_factor(div, curl, c, h), balsara_formula(div, curl, c, h), "balsara");
  }
}

TEST(PairTerms, BalsaraOffInShearOnInCompression) {
  // Pure shear v = (s y, 0, 0): div v = 0, |curl v| = s, so f = 0 exactly.
  const double c = 1.0, h = 0.1, s = 3.0;
  EXPECT_EQ(balsara_factor(0.0, s, c, h), 0.0);
  // Shear with a div v of round-off size (1e-12 s, as an SPH estimate on a lattice gives):
  // f <= 1e-12, the viscosity is off.
  EXPECT_LT(balsara_factor(1e-12 * s, s, c, h), 1e-12);
  // Pure compression v = -s x: curl v = 0, f = 3 s / (3 s + 1e-4 c/h) = 1 - 1.1e-5 here.
  const double f = balsara_factor(-3 * s, 0.0, c, h);
  EXPECT_GT(f, 1 - 1e-4 * c / h / (3 * s) - rel_tol);
  EXPECT_LE(f, 1.0);
  // Compression and shear of equal size: one half (less the 1e-4 c/h term).
  EXPECT_NEAR(balsara_factor(s, s, c, h), 0.5, 1e-4 * c / h / s);
}

// ---- Monaghan (1992) viscosity --------------------------------------------------------------
TEST(PairTerms, MonaghanViscosityMatchesFormula) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 1000; ++t) {
    const double vr = -5 * u(rng) - 1e-3, r2 = 0.01 + u(rng), h = 0.1 + u(rng);
    const double c = 0.5 + u(rng), rho = 1 + u(rng), f = u(rng);
    for (const auto& [alpha, beta] :
         {std::pair{1.0, 2.0}, std::pair{0.0, 2.0}, std::pair{1.0, 0.0}, std::pair{1.5, 3.0}})
      expect_rel(monaghan_viscosity(vr, r2, h, c, rho, alpha, beta, f),
                 monaghan_formula(vr, r2, h, c, rho, alpha, beta, f), "Pi_ij");
  }
}

TEST(PairTerms, MonaghanViscosityTermsSeparately) {
  const double vr = -2.0, r2 = 0.25, h = 0.7, c = 1.3, rho = 2.0;
  const double mu = h * vr / (r2 + 0.01 * h * h);
  // The linear (alpha) term alone and the quadratic (beta) term alone: a viscosity that lost
  // beta mu^2, or that used mu without the 0.01 h^2 softening, fails here.
  expect_rel(monaghan_viscosity(vr, r2, h, c, rho, 1.0, 0.0, 1.0), -c * mu / rho, "alpha term");
  expect_rel(monaghan_viscosity(vr, r2, h, c, rho, 0.0, 2.0, 1.0), 2.0 * mu * mu / rho,
             "beta term");
  // mu depends on h_ij: halving h_ij changes Pi (the caller's pair mean matters).
  EXPECT_GT(std::abs(monaghan_viscosity(vr, r2, h, c, rho, 1, 2, 1) -
                     monaghan_viscosity(vr, r2, 0.5 * h, c, rho, 1, 2, 1)),
            0.1 * monaghan_viscosity(vr, r2, h, c, rho, 1, 2, 1));
  // Receding or tangential pairs get none; Balsara factor 0 switches it off.
  EXPECT_EQ(monaghan_viscosity(+2.0, r2, h, c, rho, 1, 2, 1), 0.0);
  EXPECT_EQ(monaghan_viscosity(0.0, r2, h, c, rho, 1, 2, 1), 0.0);
  EXPECT_EQ(monaghan_viscosity(vr, r2, h, c, rho, 1, 2, 0.0), 0.0);
  // Approaching pairs are pushed apart: Pi > 0.
  EXPECT_GT(monaghan_viscosity(vr, r2, h, c, rho, 1, 2, 1), 0.0);
}

// ---- signal velocity (Monaghan 1997) --------------------------------------------------------
TEST(PairTerms, SignalVelocityMatchesFormula) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 1000; ++t) {
    const double ci = 1 + u(rng), cj = 1 + u(rng), w = 3 * u(rng);
    expect_rel(signal_velocity(ci, cj, w), signal_formula(ci, cj, w), "v_sig");
  }
  EXPECT_EQ(signal_velocity(1.0, 2.0, 5.0), 3.0);   // receding: the sound speeds only
  EXPECT_EQ(signal_velocity(1.0, 2.0, -1.0), 6.0);  // approaching at 1: + 3
}

// ---- conductivity signal (Price 2008) -------------------------------------------------------
TEST(PairTerms, ConductivitySignalMatchesFormula) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 1000; ++t) {
    const double Pi = 1e9 * u(rng), Pj = 1e9 * u(rng), rho = 1000 + 5000 * u(rng);
    expect_rel(conductivity_signal(Pi, Pj, rho), conductivity_formula(Pi, Pj, rho), "v_sig^u");
    EXPECT_EQ(conductivity_signal(Pi, Pj, rho), conductivity_signal(Pj, Pi, rho));  // symmetric
  }
  EXPECT_EQ(conductivity_signal(2.5e9, 2.5e9, 3000.0), 0.0);  // pressure balance: none
  expect_rel(conductivity_signal(5.0, 1.0, 4.0), 1.0, "sqrt(4/4)");
}

// ---- interface pair terms -------------------------------------------------------------------
// Geometric-density form across materials (Wadsley, Keller & Quinn 2017, MNRAS 471, 2357):
// P_i/(Omega_i rho_i rho_j) = P_i/(Omega_i rho_i^2) * rho_i/rho_j, and the j term with
// rho_j/rho_i; same material: the standard rho^-2 form (factors 1).
TEST(PairTerms, InterfacePairFactors) {
  double fi = 0, fj = 0;
  interface_pair_factors(1, 2, 8000.0, 3000.0, fi, fj);
  expect_rel(fi, 8000.0 / 3000.0, "rho_i/rho_j");
  expect_rel(fj, 3000.0 / 8000.0, "rho_j/rho_i");
  interface_pair_factors(4, 4, 8000.0, 3000.0, fi, fj);
  EXPECT_EQ(fi, 1.0);
  EXPECT_EQ(fj, 1.0);
}

// rho_i = S_i / (1 - F_i) with 1 - F_i floored at interface_min_fraction (interface.hpp).
TEST(PairTerms, InterfaceDensity) {
  bool floored = true;
  expect_rel(interface_density(2400.0, 0.25, floored), 3200.0, "S/(1-F)");
  EXPECT_FALSE(floored);
  expect_rel(interface_density(2400.0, 0.95, floored), 2400.0 / interface_min_fraction, "floored");
  EXPECT_TRUE(floored);
}

// ---- minimum image --------------------------------------------------------------------------
// The pair loops' separations along a periodic axis: the shortest image, |d| <= L/2. Against
// the test's own construction (shortest of d - L, d, d + L), exactly: both are one subtraction.
TEST(PairTerms, MinimumImageMatchesShortestImage) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const double L : {1.0, 2.5, 1e7}) {
    for (int t = 0; t < 2000; ++t) {
      const double a = L * u(rng), b = L * u(rng);  // two points in [0, L)
      const double d = a - b;
      const double want = sph::test::own_min_image(d, true, L);
      EXPECT_EQ(sph::tree::wrap_separation(d, true, L), want) << "d " << d << " L " << L;
      EXPECT_LE(std::abs(want), 0.5 * L);
      EXPECT_EQ(sph::tree::wrap_separation(d, false, L), d);  // open axis: unchanged
    }
    // Both sides of the box, close to the faces.
    EXPECT_EQ(sph::tree::wrap_separation(0.9 * L, true, L),
              sph::test::own_min_image(0.9 * L, true, L));
    EXPECT_EQ(sph::tree::wrap_separation(-0.9 * L, true, L),
              sph::test::own_min_image(-0.9 * L, true, L));
  }
}

}  // namespace
