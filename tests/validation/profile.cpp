// Hydrostatic profiles against analytic structure (sph/icgen/profile.hpp).
// Tolerances: the solver's stated accuracy is |m(0)|/M <= 1e-6 (root) with ODE relative
// tolerance 1e-10; issue 6 asks for the analytic cases to 1e-5 and for mass conservation to
// 1e-6. Where a test is tighter, the comment says why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sph/core/constants.hpp"
#include "sph/icgen/profile.hpp"

namespace {

using sph::constants::G;
using sph::constants::pi;
using namespace sph::icgen;

ProfileLayer layer(LayerEos eos, double fraction, Thermal thermal = {}) {
  return ProfileLayer{std::move(eos), fraction, thermal};
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Simpson's rule of 4 pi r^2 rho over each layer's rows (uniform in r within a layer, an
/// even number of intervals), accumulated from the centre; returns the largest deviation
/// from m_enc at the layer tops, relative to M.
double mass_conservation_error(const Profile& p) {
  double enclosed = 0, worst = 0;
  std::size_t i = 0;
  while (i < p.points.size()) {
    std::size_t j = i;
    while (j + 1 < p.points.size() && p.points[j + 1].layer == p.points[i].layer) ++j;
    const std::size_t n = j - i;  // intervals in this layer
    EXPECT_EQ(n % 2, 0u);
    const double h = (p.points[j].r - p.points[i].r) / static_cast<double>(n);
    double s = 0;
    for (std::size_t k = i; k <= j; ++k) {
      const double f = 4 * pi * p.points[k].r * p.points[k].r * p.points[k].rho;
      const double w = (k == i || k == j) ? 1.0 : ((k - i) % 2 ? 4.0 : 2.0);
      s += w * f;
    }
    enclosed += s * h / 3.0;
    worst = std::max(worst, std::abs(enclosed - p.points[j].m) / p.mass);
    i = j + 1;
  }
  return worst;
}

TEST(Profile, UniformIncompressibleSphere) {
  const double rho = 5000.0, M = sph::constants::earth_mass;
  ProfileSpec spec;
  spec.layers = {layer(incompressible_eos(rho), 1.0)};
  spec.mass = M;
  const Profile p = solve_profile(spec);
  const double R = std::cbrt(3 * M / (4 * pi * rho));
  // P_c = 2 pi G rho^2 R^2 / 3 (plus the surface pressure).
  const double Pc = 2 * pi * G * rho * rho * R * R / 3 + spec.surface_pressure;
  EXPECT_LT(rel(p.radius, R), 1e-5);
  EXPECT_LT(rel(p.P_center, Pc), 1e-5);
  EXPECT_LT(rel(p.rho_center, rho), 1e-12);
  // I/(M R^2) = 2/5 for a uniform sphere.
  EXPECT_LT(rel(p.moment_of_inertia_factor, 0.4), 1e-5);
  // P(r) = P_s + (2 pi / 3) G rho^2 (R^2 - r^2) at every row.
  double worst = 0;
  for (const auto& q : p.points)
    worst = std::max(worst, std::abs(q.P - (spec.surface_pressure +
                                            2 * pi * G * rho * rho * (R * R - q.r * q.r) / 3)) /
                                Pc);
  EXPECT_LT(worst, 1e-5);
  EXPECT_LE(p.centre_mass_residual, 1e-6);
  EXPECT_LT(mass_conservation_error(p), 1e-6);
  std::printf("measured: uniform: dR/R = %.1e, dP_c/P_c = %.1e, max dP/P_c = %.1e, dI = %.1e, "
              "mass %.1e, |m(0)|/M = %.1e\n",
              rel(p.radius, R), rel(p.P_center, Pc), worst,
              rel(p.moment_of_inertia_factor, 0.4), mass_conservation_error(p),
              p.centre_mass_residual);
  EXPECT_GE(p.points.size(), 300u);
  EXPECT_DOUBLE_EQ(p.points.front().r, 0.0);
  EXPECT_DOUBLE_EQ(p.points.back().r, p.radius);
}

TEST(Profile, RadiusGivenFindsMass) {
  const double rho = 3000.0, R = 2.0e6;
  ProfileSpec spec;
  spec.layers = {layer(incompressible_eos(rho), 1.0)};
  spec.radius = R;
  const Profile p = solve_profile(spec);
  EXPECT_LT(rel(p.mass, 4 * pi * rho * R * R * R / 3), 1e-5);
}

TEST(Profile, PolytropeN1MatchesLaneEmden) {
  // n = 1: theta = sin(xi)/xi, xi_1 = pi, R = pi alpha, alpha^2 = K / (2 pi G),
  // M = 4 pi alpha^3 rho_c xi_1^2 |theta'(xi_1)| = 4 pi^2 alpha^3 rho_c (Chandrasekhar 1939).
  const double R = 7.0e6;
  const double alpha = R / pi;
  const double K = 2 * pi * G * alpha * alpha;
  const double M = sph::constants::earth_mass;
  const double rho_c = M / (4 * pi * pi * alpha * alpha * alpha);
  ProfileSpec spec;
  spec.layers = {layer(polytrope_eos(K, 1.0), 1.0)};
  spec.mass = M;
  // Lane-Emden's surface is P = 0; P_s = 1e-16 P_c puts rho_s = 1e-8 rho_c, which moves the
  // surface by ~1e-8 R, far below the 1e-5 tested.
  spec.surface_pressure = 1e-16 * K * rho_c * rho_c;
  const Profile p = solve_profile(spec);
  EXPECT_LT(rel(p.radius, R), 1e-5);
  EXPECT_LT(rel(p.rho_center, rho_c), 1e-5);
  EXPECT_LT(rel(p.P_center, K * rho_c * rho_c), 1e-5);
  double worst = 0;
  for (const auto& q : p.points) {
    const double xi = q.r / alpha;
    const double theta = xi > 0 ? std::sin(xi) / xi : 1.0;
    worst = std::max(worst, std::abs(q.rho - rho_c * theta) / rho_c);
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(mass_conservation_error(p), 1e-6);
  // I/(M R^2) of the n = 1 polytrope: 2/3 - 4/pi^2 (integral of rho r^4 with sin(xi)/xi).
  EXPECT_LT(rel(p.moment_of_inertia_factor, 2.0 / 3.0 - 4.0 / (pi * pi)), 1e-5);
  std::printf("measured: n=1 polytrope: dR/R = %.1e, drho_c = %.1e, dP_c = %.1e, max drho/rho_c "
              "= %.1e, dI = %.1e, mass %.1e\n",
              rel(p.radius, R), rel(p.rho_center, rho_c), rel(p.P_center, K * rho_c * rho_c),
              worst, rel(p.moment_of_inertia_factor, 2.0 / 3.0 - 4.0 / (pi * pi)),
              mass_conservation_error(p));
}

TEST(Profile, TwoLayerIncompressible) {
  // Core rho1 to r1, mantle rho2 to R. Hydrostatic P(r), P(R) = P_s:
  //   mantle: P = P_s + (2 pi/3) G rho2^2 (R^2 - r^2) + (4 pi/3) G rho2 (rho1 - rho2) r1^3 (1/r - 1/R)
  //   core:   P = P(r1) + (2 pi/3) G rho1^2 (r1^2 - r^2)
  const double rho1 = 10000, rho2 = 3000, M = 0.107 * sph::constants::earth_mass, f1 = 0.3;
  ProfileSpec spec;
  spec.layers = {layer(incompressible_eos(rho1, 450, 100, "core"), f1),
                 layer(incompressible_eos(rho2, 800, 101, "mantle"), 1 - f1)};
  spec.mass = M;
  const Profile p = solve_profile(spec);
  const double r1 = std::cbrt(3 * f1 * M / (4 * pi * rho1));
  const double R = std::cbrt(r1 * r1 * r1 + 3 * (1 - f1) * M / (4 * pi * rho2));
  const double Ps = spec.surface_pressure;
  auto P_exact = [&](double r) {
    const double Pm = [&](double x) {
      return Ps + 2 * pi / 3 * G * rho2 * rho2 * (R * R - x * x) +
             4 * pi / 3 * G * rho2 * (rho1 - rho2) * r1 * r1 * r1 * (1 / x - 1 / R);
    }(std::max(r, r1));
    return r >= r1 ? Pm : Pm + 2 * pi / 3 * G * rho1 * rho1 * (r1 * r1 - r * r);
  };
  EXPECT_LT(rel(p.radius, R), 1e-5);
  ASSERT_EQ(p.layer_radii.size(), 2u);
  EXPECT_LT(rel(p.layer_radii[0], r1), 1e-5);
  EXPECT_LT(rel(p.P_center, P_exact(0)), 1e-5);
  EXPECT_LT(rel(p.P_boundaries[0], P_exact(r1)), 1e-5);
  double worst = 0;
  for (const auto& q : p.points) worst = std::max(worst, std::abs(q.P - P_exact(q.r)) / p.P_center);
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(mass_conservation_error(p), 1e-6);
  std::printf("measured: two-layer: dR/R = %.1e, dr1/r1 = %.1e, dP_c = %.1e, dP_cmb = %.1e, "
              "max dP/P_c = %.1e, mass %.1e\n",
              rel(p.radius, R), rel(p.layer_radii[0], r1), rel(p.P_center, P_exact(0)),
              rel(p.P_boundaries[0], P_exact(r1)), worst, mass_conservation_error(p));
  // Both sides of the density jump, at the same radius, with P and T continuous.
  int jumps = 0;
  for (std::size_t i = 1; i < p.points.size(); ++i) {
    const auto &a = p.points[i - 1], &b = p.points[i];
    EXPECT_LE(a.r, b.r);
    if (a.layer != b.layer) {
      ++jumps;
      EXPECT_EQ(a.r, b.r);
      EXPECT_EQ(a.P, b.P);
      EXPECT_EQ(a.T, b.T);
      EXPECT_EQ(a.rho, rho1);
      EXPECT_EQ(b.rho, rho2);
      EXPECT_EQ(a.material_id, 100);
      EXPECT_EQ(b.material_id, 101);
    }
  }
  EXPECT_EQ(jumps, 1);
  // Queries for icgen body.
  EXPECT_EQ(p.layer_at(0.5 * r1), 0);
  EXPECT_EQ(p.layer_at(0.5 * (r1 + R)), 1);
  EXPECT_EQ(p.at(r1, 0).rho, rho1);
  EXPECT_EQ(p.at(r1, 1).rho, rho2);
  EXPECT_LT(rel(p.radius_enclosing(f1 * M), r1), 1e-6);
  EXPECT_LT(rel(p.at(0.5 * R).P, P_exact(0.5 * R)), 1e-5);
  // m(r) between rows: interpolated in r^3, exact for uniform layers (to the ODE's 1e-10).
  const double r_mid = 0.8 * R;  // in the mantle (r1 ~ 0.49 R)
  EXPECT_LT(rel(p.at(r_mid).m, f1 * M + 4 * pi / 3 * rho2 * (r_mid * r_mid * r_mid - r1 * r1 * r1)),
            1e-8);
  const double r_in = 0.013 * r1;
  EXPECT_LT(rel(p.at(r_in).m, 4 * pi / 3 * rho1 * r_in * r_in * r_in), 1e-8);
}

TEST(Profile, PowerLawTemperatureFixedAtLayerTop) {
  // A polytrope that reports T: T = K_T rho^a with T = T_s at the surface, so that
  // T(r) / T_s = (rho(r) / rho_s)^a exactly, whatever the structure.
  const double K = 2 * pi * G * std::pow(7.0e6 / pi, 2);
  ProfileSpec spec;
  spec.layers = {layer(polytrope_eos(K, 1.0), 1.0, {ThermalKind::power_law, 0.25})};
  spec.mass = sph::constants::earth_mass;
  spec.surface_pressure = 1e6;
  spec.surface_temperature = 300;
  const Profile p = solve_profile(spec);
  const double rho_s = p.points.back().rho;
  for (const auto& q : p.points) EXPECT_LT(rel(q.T, 300 * std::pow(q.rho / rho_s, 0.25)), 1e-9);
}

}  // namespace
