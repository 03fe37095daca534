// Tillotson EOS: pressures against the published formula, continuity across the region
// boundaries, c^2 against dP/drho along the adiabat (blended in the hybrid region, and bounded
// in far-expanded debris), P(rho0, 0) = 0, temperature round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sph/eos/material_data.hpp"
#include "sph/eos/materials.hpp"

namespace {

// The parameters as published (VALIDATION.md table: Melosh 1989 app. II; Benz & Asphaug 1999;
// SWIFT's ice), typed here independently of material_data.cpp.
struct Published {
  int id;
  double rho0, a, b, A, B, E0, E_iv, E_cv, alpha, beta;
};
const std::vector<Published> kPublished = {
    {100, 7800, 0.5, 1.5, 1.28e11, 1.05e11, 9.5e6, 2.4e6, 8.67e6, 5, 5},
    {101, 2680, 0.5, 1.3, 1.8e10, 1.8e10, 1.6e7, 3.5e6, 1.8e7, 5, 5},
    {102, 998, 0.7, 0.15, 2.18e9, 1.325e10, 7.0e6, 4.19e5, 2.69e6, 10, 5},
    {103, 2700, 0.5, 1.5, 2.67e10, 2.67e10, 4.87e8, 4.72e6, 1.82e7, 5, 5},
    {104, 1293, 0.3, 0.1, 1.07e10, 6.5e10, 1.0e7, 7.73e5, 3.04e6, 10, 5},
};

// Melosh (1989) eqs. AII-1 (compressed), AII-2 (expanded) and the linear blend in u between
// E_iv and E_cv (Benz & Asphaug 1999), written once, from the paper.
double melosh_compressed(const Published& p, double rho, double u) {
  const double eta = rho / p.rho0, mu = eta - 1.0;
  const double omega = u / (p.E0 * eta * eta) + 1.0;
  return (p.a + p.b / omega) * rho * u + p.A * mu + p.B * mu * mu;
}
double melosh_expanded(const Published& p, double rho, double u) {
  const double eta = rho / p.rho0, mu = eta - 1.0;
  const double omega = u / (p.E0 * eta * eta) + 1.0;
  const double z = p.rho0 / rho - 1.0;
  return p.a * rho * u +
         (p.b * rho * u / omega + p.A * mu * std::exp(-p.beta * z)) * std::exp(-p.alpha * z * z);
}
double melosh_pressure(const Published& p, double rho, double u) {
  if (rho >= p.rho0 || u <= p.E_iv) return melosh_compressed(p, rho, u);
  if (u >= p.E_cv) return melosh_expanded(p, rho, u);
  return ((u - p.E_iv) * melosh_expanded(p, rho, u) + (p.E_cv - u) * melosh_compressed(p, rho, u)) /
         (p.E_cv - p.E_iv);
}

// (dP/drho)_s of a pressure function P(rho, u): central difference along the adiabat
// du/drho = P/rho^2, each side reached by one RK4 step of h = 1e-4 rho (truncation ~1e-8
// relative).
template <class Pressure>
double adiabatic_c2(Pressure P, double rho, double u) {
  auto step = [&](double h) {
    auto f = [&](double r, double uu) { return P(r, uu) / (r * r); };
    const double k1 = f(rho, u), k2 = f(rho + h / 2, u + h / 2 * k1),
                 k3 = f(rho + h / 2, u + h / 2 * k2), k4 = f(rho + h, u + h * k3);
    return u + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  const double h = 1e-4 * rho;
  return (P(rho + h, step(h)) - P(rho - h, step(-h))) / (2 * h);
}

sph::eos::Material without_sound_speed_floor(int id) {
  sph::eos::Material m = *sph::eos::find_builtin_material(id);
  m.tillotson.c_min_fraction = 0;
  return m;
}

const sph::eos::Materials& mats() {
  static const sph::eos::Materials m = sph::eos::Materials::with_builtins();
  return m;
}

}  // namespace

// Reference states in each region, chosen where the published P is positive and outside the
// water/ice cut-off (eta >= 0.925), so that the floor and ramp do not act. Tolerance 1e-12
// relative: the same formula evaluated in a different order, double rounding only.
TEST(EosTillotson, PressureMatchesPublishedFormula) {
  for (const auto& p : kPublished) {
    const std::vector<std::pair<double, double>> states = {
        {1.3 * p.rho0, 0.5 * p.E_iv},              // compressed
        {2.0 * p.rho0, 3.0 * p.E_cv},              // compressed, hot
        {0.95 * p.rho0, 0.5 * (p.E_iv + p.E_cv)},  // hybrid
        {0.5 * p.rho0, 2.0 * p.E_cv},              // expanded
        {0.05 * p.rho0, 10.0 * p.E_cv},            // expanded, vapour
    };
    for (const auto& [rho, u] : states) {
      const double ref = melosh_pressure(p, rho, u);
      ASSERT_GT(ref, 0) << p.id;
      EXPECT_NEAR(mats().pressure(p.id, rho, u), ref, 1e-12 * std::fabs(ref))
          << "material " << p.id << " rho " << rho << " u " << u;
    }
  }
}

// P(rho0, u = 0) = 0: mu = 0 and u = 0 remove every term (Melosh AII-1). Exact.
TEST(EosTillotson, ZeroPressureAtReferenceState) {
  for (const auto& p : kPublished) EXPECT_EQ(mats().pressure(p.id, p.rho0, 0.0), 0.0) << p.id;
}

// Continuity across rho = rho0 (at hybrid u), u = E_iv and u = E_cv (at rho < rho0): steps of
// 1e-9 relative either side; the jump must be below 1e-6 of P (the slopes times the step are
// ~1e-8 of P; a discontinuity would be O(1)).
TEST(EosTillotson, PressureContinuousAcrossRegionBoundaries) {
  const double e = 1e-9;
  for (const auto& p : kPublished) {
    const double um = 0.5 * (p.E_iv + p.E_cv);
    auto check = [&](double r1, double u1, double r2, double u2, const char* what) {
      const double P1 = mats().pressure(p.id, r1, u1), P2 = mats().pressure(p.id, r2, u2);
      EXPECT_NEAR(P1, P2, 1e-6 * std::fmax(std::fabs(P1), 1.0)) << p.id << " " << what;
    };
    check(p.rho0 * (1 - e), um, p.rho0 * (1 + e), um, "rho = rho0");
    check(0.95 * p.rho0, p.E_iv * (1 - e), 0.95 * p.rho0, p.E_iv * (1 + e), "u = E_iv");
    check(0.95 * p.rho0, p.E_cv * (1 - e), 0.95 * p.rho0, p.E_cv * (1 + e), "u = E_cv");
    check(0.5 * p.rho0, p.E_cv * (1 - e), 0.5 * p.rho0, p.E_cv * (1 + e), "u = E_cv, rho0/2");
  }
}

// Outside the hybrid region, c^2 = (dP/drho)_s against the adiabatic central difference of the
// library's own P, with the sound-speed floor off (c_min_fraction = 0). Tolerance 1e-6 relative
// (truncation ~1e-8).
TEST(EosTillotson, SoundSpeedMatchesAdiabaticDerivative) {
  for (const auto& p : kPublished) {
    const sph::eos::Material m = without_sound_speed_floor(p.id);
    const std::vector<std::pair<double, double>> states = {
        {1.3 * p.rho0, 0.5 * p.E_iv},
        {2.0 * p.rho0, 3.0 * p.E_cv},
        {0.5 * p.rho0, 2.0 * p.E_cv},
        {0.05 * p.rho0, 10.0 * p.E_cv},
    };
    for (const auto& [rho, u] : states) {
      auto P = [&](double r, double uu) { return sph::eos::material_pressure(m, r, uu); };
      const double c2_num = adiabatic_c2(P, rho, u);
      const double c = sph::eos::evaluate_state(m, rho, u).c;
      EXPECT_NEAR(c * c, c2_num, 1e-6 * std::fabs(c2_num)) << p.id << " rho " << rho << " u " << u;
    }
  }
}

// In the hybrid region c^2 is the blend in u of the two branches' adiabatic c^2 (SWIFT's
// choice; tillotson.hpp says why not the derivative of the blended P). Each branch's c^2 comes
// from the adiabatic difference of the test's own published formula; tolerance 1e-6 relative.
TEST(EosTillotson, HybridSoundSpeedBlendsTheBranches) {
  for (const auto& p : kPublished) {
    const sph::eos::Material m = without_sound_speed_floor(p.id);
    for (double f : {0.3, 0.7}) {
      const double rho = 0.95 * p.rho0, u = p.E_iv + f * (p.E_cv - p.E_iv);
      auto Pc = [&](double r, double uu) { return melosh_compressed(p, r, uu); };
      auto Pe = [&](double r, double uu) { return melosh_expanded(p, r, uu); };
      const double c2_ref = f * adiabatic_c2(Pe, rho, u) + (1 - f) * adiabatic_c2(Pc, rho, u);
      ASSERT_GT(c2_ref, 0) << p.id;
      const double c = sph::eos::evaluate_state(m, rho, u).c;
      EXPECT_NEAR(c * c, c2_ref, 1e-6 * c2_ref) << p.id << " f " << f;
    }
  }
}

// With the blend, c is continuous at u = E_iv and u = E_cv (steps of 1e-9 relative either
// side; jump below 1e-6 of c, where the derivative of the blended P jumped by O(1)).
TEST(EosTillotson, SoundSpeedContinuousAcrossRegionBoundaries) {
  const double e = 1e-9;
  for (const auto& p : kPublished) {
    const sph::eos::Material m = without_sound_speed_floor(p.id);
    const double rho = 0.95 * p.rho0;
    for (double E : {p.E_iv, p.E_cv}) {
      const double c1 = sph::eos::evaluate_state(m, rho, E * (1 - e)).c;
      const double c2 = sph::eos::evaluate_state(m, rho, E * (1 + e)).c;
      EXPECT_NEAR(c1, c2, 1e-6 * c1) << p.id << " u " << E;
    }
  }
}

// Far-expanded debris in the hybrid region (the 1e6 giant impact's iron particle at
// rho = 0.0665 kg/m^3 and u just below E_cv had c = 366 km/s). For eta <= 0.1, exp(-alpha nu^2)
// <= e^-405 leaves P_e = a rho u, whose c^2 is a (1 + a) u; the compressed branch there is in
// tension and floored. So c may not exceed the larger of the floor sqrt(A/rho0) and the vapour's
// sqrt(a (1 + a) E_cv), for iron, granite and basalt, across E_iv..E_cv (1e-9 slack: rounding).
TEST(EosTillotson, SoundSpeedBoundedInFarExpandedHybridStates) {
  for (const auto& p : kPublished) {
    if (p.B > p.A) continue;  // water and ice: their cold-expanded cut-off sets P_c = 0 there
    const double bound2 = std::fmax(p.A / p.rho0, p.a * (1 + p.a) * p.E_cv);
    for (double eta : {0.1, 1e-2, 1e-4, 8.5e-6, 1e-8})
      for (double f : {1e-9, 0.01, 0.5, 0.99, 1.0 - 4e-6, 1.0 - 1e-9}) {
        const double rho = eta * p.rho0, u = p.E_iv + f * (p.E_cv - p.E_iv);
        const double c = mats().state(p.id, rho, u).c;
        EXPECT_LE(c * c, bound2 * (1 + 1e-9)) << p.id << " eta " << eta << " f " << f;
      }
  }
}

// Floors: cold expanded granite goes to P_min = 0 (no tension) with c at the floor sqrt(A/rho0).
TEST(EosTillotson, FloorAndCutOff) {
  const auto s = mats().state(101, 0.8 * 2680, 1e4);
  EXPECT_EQ(s.P, 0.0);
  EXPECT_NEAR(s.c, std::sqrt(1.8e10 / 2680), 1e-9 * s.c);
  // Water below eta_zero = 0.875 at small u: the compressed branch is cut to zero (otherwise
  // B - A = 11 GPa of spurious pressure).
  EXPECT_EQ(mats().pressure(102, 0.5 * 998, 1e3), 0.0);
}

// u = u_cold(rho) + c_v T and back: relative 1e-12 (the same interpolated u_cold both ways).
TEST(EosTillotson, TemperatureRoundTrip) {
  for (const auto& p : kPublished)
    for (double f : {0.5, 1.0, 1.5, 3.0})
      for (double T : {10.0, 300.0, 5000.0}) {
        const double rho = f * p.rho0;
        const double u = mats().internal_energy(p.id, rho, T);
        EXPECT_NEAR(mats().temperature(p.id, rho, u), T, 1e-9 * T) << p.id << " " << rho;
        EXPECT_NEAR(mats().internal_energy(p.id, rho, mats().temperature(p.id, rho, u)), u,
                    1e-12 * u);
      }
}

// u_cold(rho) against an independent RK4 integration of du/drho = P/rho^2 with the test's
// own formula, 20000 steps from rho0: agreement 1e-7 relative (RK4 error ~1e-14; the
// library's Hermite table ~1e-9).
TEST(EosTillotson, ColdCurveMatchesIndependentIntegration) {
  for (const auto& p : kPublished) {
    const double rho1 = 2.0 * p.rho0;
    const int n = 20000;
    const double h = (rho1 - p.rho0) / n;
    double r = p.rho0, u = 0;
    auto f = [&](double rr, double uu) {
      return std::fmax(melosh_pressure(p, rr, uu), 0.0) / (rr * rr);
    };
    for (int i = 0; i < n; ++i) {
      const double k1 = f(r, u), k2 = f(r + h / 2, u + h / 2 * k1),
                   k3 = f(r + h / 2, u + h / 2 * k2), k4 = f(r + h, u + h * k3);
      u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      r += h;
    }
    EXPECT_NEAR(mats().internal_energy(p.id, rho1, 0.0), u, 1e-7 * u) << p.id;
    EXPECT_NEAR(mats().internal_energy(p.id, p.rho0, 0.0), 0.0, 1e-6) << p.id;
  }
}

// density(P, T) inverts P(rho, u(rho, T)) on the condensed branch: 1e-9 relative.
TEST(EosTillotson, DensityFromPressureAndTemperature) {
  for (const auto& p : kPublished)
    for (double f : {1.0, 1.2, 2.0})
      for (double T : {300.0, 2000.0}) {
        const double rho = f * p.rho0;
        const double P = mats().pressure(p.id, rho, mats().internal_energy(p.id, rho, T));
        EXPECT_NEAR(mats().density(p.id, P, T), rho, 1e-9 * rho)
            << p.id << " f " << f << " T " << T;
      }
  // Surface of a granite body: 1 bar, 300 K is slightly expanded, below rho0.
  const double rs = mats().density(101, 1e5, 300);
  EXPECT_LT(rs, 2680);
  EXPECT_GT(rs, 2400);
  EXPECT_EQ(mats().reference_density(101), 2680);
}

// The adiabat there and back returns to the start (ODE tolerance 1e-12 -> 1e-8 relative), and
// it obeys du/drho = P/rho^2 at the start (central difference, 1e-5 relative).
TEST(EosTillotson, AdiabatHelper) {
  const double rho0 = 2680, u0 = 1e6;
  const double u1 = mats().internal_energy_on_adiabat(101, rho0, u0, 1.5 * rho0);
  EXPECT_NEAR(mats().internal_energy_on_adiabat(101, 1.5 * rho0, u1, rho0), u0, 1e-8 * u0);
  const double h = 1e-4 * rho0;
  const double d = (mats().internal_energy_on_adiabat(101, rho0, u0, rho0 + h) -
                    mats().internal_energy_on_adiabat(101, rho0, u0, rho0 - h)) /
                   (2 * h);
  const double P = mats().pressure(101, rho0, u0);
  EXPECT_NEAR(d, P / (rho0 * rho0), 1e-5 * P / (rho0 * rho0));
}

// The floor of u (Materials::lowest_internal_energy): -E0 eta^2 / 2 for Tillotson, omega = 1/2
// of the published formula (exact: one product), 0 for the ideal gas. Between that floor and
// u = 0 the EOS stays usable: P finite and at or above P_min, c finite and at or above the
// floor sqrt(A/rho0) (the kicks let u reach these states; a NaN or a negative c^2 there would
// stop a run).
TEST(EosTillotson, EnergyFloorIsHalfTheSingularityAndTheStatesAboveItAreUsable) {
  for (const Published& p : kPublished) {
    for (double eta : {0.5, 0.9, 1.0, 1.03, 1.5}) {
      const double rho = eta * p.rho0;
      const double floor = mats().lowest_internal_energy(p.id, rho);
      EXPECT_DOUBLE_EQ(floor, -0.5 * p.E0 * eta * eta) << p.id << " eta " << eta;
      for (double f : {1.0, 0.5, 1e-2, 1e-4}) {
        const auto s = mats().state(p.id, rho, f * floor);
        EXPECT_TRUE(std::isfinite(s.P) && s.P >= 0.0)
            << p.id << " eta " << eta << " u " << f * floor;
        EXPECT_TRUE(std::isfinite(s.c) && s.c >= std::sqrt(p.A / p.rho0) * (1 - 1e-12))
            << p.id << " eta " << eta << " u " << f * floor;
      }
    }
  }
  EXPECT_EQ(mats().lowest_internal_energy(0, 1.0), 0.0);
  EXPECT_FALSE(mats().lowest_internal_energy_is_zero());
  sph::eos::Materials gas;
  gas.add_builtin(0);
  EXPECT_TRUE(gas.lowest_internal_energy_is_zero());
}
