// Power-law temperature profiles T = K rho^A (WoMa's power=A) for every exponent WoMa's
// examples use, checked against the equations they must satisfy rather than against our own
// earlier output: hydrostatic equilibrium and the mass column by independent quadrature of the
// rows, the power law itself, and the condensed branch (issue 23: power=2 used to run away to
// a vapour root at the surface).
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/profile_materials.hpp"

namespace {

using namespace sph::icgen;
namespace constants = sph::constants;

ProfileSpec two_layer(int mantle_id, double mass_earths, double exponent) {
  ProfileSpec spec;
  const Thermal thermal{ThermalKind::power_law, exponent};
  spec.layers = {ProfileLayer{builtin_layer_eos(100, "iron"), 0.3, thermal},
                 ProfileLayer{builtin_layer_eos(mantle_id, "mantle"), 0.7, thermal}};
  spec.mass = mass_earths * constants::earth_mass;
  spec.surface_pressure = 1e5;
  spec.surface_temperature = 300;
  spec.rows = 4000;
  return spec;
}

struct Case {
  int mantle_id;
  double mass_earths;
  double exponent;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << "material " << c.mantle_id << ", " << c.mass_earths << " M_E, power=" << c.exponent;
}

class PowerLawProfile : public ::testing::TestWithParam<Case> {};

TEST_P(PowerLawProfile, IsHydrostaticCondensedAndFollowsItsPowerLaw) {
  const Case c = GetParam();
  const Profile p = solve_profile(two_layer(c.mantle_id, c.mass_earths, c.exponent));
  const double G = constants::G;
  const auto& pts = p.points;
  ASSERT_GT(pts.size(), 100u);
  EXPECT_LE(p.centre_mass_residual, p.tolerance);

  // The power law with K fixed at each layer's top, T continuous across the boundary. The
  // solver returns T from the same formula after a root in rho to 1e-14 in ln rho: 1e-12.
  double worst_law = 0;
  for (const auto& q : pts) {
    const double T_top = p.T_boundaries[q.layer];
    const ProfilePoint top = p.at(p.layer_radii[q.layer], q.layer);
    worst_law =
        std::max(worst_law, std::abs(q.T / (T_top * std::pow(q.rho / top.rho, c.exponent)) - 1.0));
  }
  EXPECT_LT(worst_law, 1e-12);

  // Condensed branch: every row at least 90% of its material's reference density (granite
  // and basalt at 1 bar and 300 K sit at 0.94 rho0 on Tillotson's cold curve; a vapour root is
  // below 1e-3 rho0), and the density grows inward within each layer.
  const double rho0[2] = {7800, c.mantle_id == 101 ? 2680.0 : 2700.0};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_GT(pts[i].rho, 0.9 * rho0[pts[i].layer]) << "row " << i;
    if (i > 0 && pts[i].layer == pts[i - 1].layer) {
      EXPECT_LE(pts[i].rho, pts[i - 1].rho * (1 + 1e-12)) << "row " << i;
    }
  }

  // Hydrostatic equilibrium from the rows alone: dP/dr = -G m rho / r^2 by central
  // differences (error (dr^2/6) P''' / P' ~ (R/1300)^2 / R^2 ~ 1e-6 on 4000 rows; 1e-4 leaves
  // room for the steeper near-centre and near-surface rows), and m(r) against Simpson's rule
  // on 4 pi r^2 rho over each layer (1e-6 of M for the same reason).
  double worst_hse = 0;
  for (std::size_t i = 2; i + 2 < pts.size(); ++i) {
    const auto &a = pts[i - 1], &q = pts[i], &b = pts[i + 1];
    if (a.layer != q.layer || b.layer != q.layer || q.r < 0.01 * p.radius) continue;
    const double dPdr = (b.P - a.P) / (b.r - a.r);
    const double expected = -G * q.m * q.rho / (q.r * q.r);
    worst_hse = std::max(worst_hse, std::abs(dPdr / expected - 1.0));
  }
  EXPECT_LT(worst_hse, 1e-4);
  double mass = 0;
  for (std::size_t i = 0; i + 2 < pts.size();) {
    const auto &a = pts[i], &q = pts[i + 1], &b = pts[i + 2];
    if (a.layer != b.layer || q.layer != a.layer) {
      ++i;
      continue;
    }
    auto f = [](const ProfilePoint& x) { return 4 * constants::pi * x.r * x.r * x.rho; };
    mass += (b.r - a.r) / 6.0 * (f(a) + 4 * f(q) + f(b));
    i += 2;
  }
  EXPECT_NEAR(mass / p.mass, 1.0, 1e-6);
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  std::string s = c.mantle_id == 101 ? "granite" : "basalt";
  s += c.mass_earths < 0.5 ? "_mars" : "_earth";
  s += "_power" + std::to_string(static_cast<int>(c.exponent * 10));
  return s;
}

INSTANTIATE_TEST_SUITE_P(Exponents, PowerLawProfile,
                         ::testing::Values(Case{101, 0.107, 0.0}, Case{101, 0.107, 0.5},
                                           Case{101, 0.107, 1.0}, Case{101, 0.107, 2.0},
                                           Case{101, 0.107, 3.0}, Case{101, 1.0, 1.0},
                                           Case{101, 1.0, 2.0}, Case{101, 1.0, 3.0},
                                           Case{103, 0.107, 2.0}, Case{103, 1.0, 1.0},
                                           Case{103, 1.0, 2.0}, Case{103, 1.0, 3.0}),
                         case_name);

TEST(PowerLawProfile, InvertedLayersAndThreeLayers) {
  // Any layer order: granite under iron (unphysical, but an equation like any other) and a
  // three-layer iron/granite/ice body, each for A = 1, 2, 3.
  for (double a : {1.0, 2.0, 3.0}) {
    const Thermal t{ThermalKind::power_law, a};
    ProfileSpec inverted;
    inverted.layers = {ProfileLayer{builtin_layer_eos(101, "granite"), 0.4, t},
                       ProfileLayer{builtin_layer_eos(100, "iron"), 0.6, t}};
    inverted.mass = 0.5 * constants::earth_mass;
    const Profile pi = solve_profile(inverted);
    EXPECT_GT(pi.T_center, 300.0) << "A = " << a;
    ProfileSpec three;
    three.layers = {ProfileLayer{builtin_layer_eos(100, "iron"), 0.2, t},
                    ProfileLayer{builtin_layer_eos(101, "granite"), 0.6, t},
                    ProfileLayer{builtin_layer_eos(104, "ice"), 0.2, t}};
    three.mass = 0.5 * constants::earth_mass;
    const Profile p3 = solve_profile(three);
    EXPECT_EQ(p3.layer_radii.size(), 3u);
    EXPECT_LE(p3.centre_mass_residual, p3.tolerance) << "A = " << a;
  }
}

TEST(PowerLawProfile, VapourAnchorIsRefusedWithWhatToChange) {
  // Tillotson water at 1 bar and 300 K lies beyond its incipient vaporisation energy (c_v T =
  // 1.26 MJ/kg > E_iv = 0.42 MJ/kg): its top density is 0.31 kg/m^3, and T = K rho anchored
  // there would reach ~1e6 K at 998 kg/m^3. The body used to swell to 64 000 km.
  ProfileSpec spec;
  const Thermal t{ThermalKind::power_law, 1.0};
  spec.layers = {ProfileLayer{builtin_layer_eos(100, "iron"), 0.3, t},
                 ProfileLayer{builtin_layer_eos(103, "basalt"), 0.5, t},
                 ProfileLayer{builtin_layer_eos(102, "water"), 0.2, t}};
  spec.mass = 0.5 * constants::earth_mass;
  try {
    (void)solve_profile(spec);
    FAIL() << "a power law anchored on the vapour branch was accepted";
  } catch (const sph::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("layer 3 (water)"), std::string::npos) << what;
    EXPECT_NE(what.find("the surface"), std::string::npos) << what;
    EXPECT_NE(what.find("lower the surface temperature"), std::string::npos) << what;
  }
  // The same layer isothermal is the documented (warned) vapour-density layer, and solves.
  spec.layers[2].thermal = Thermal{ThermalKind::isothermal, 0.0};
  EXPECT_NO_THROW((void)solve_profile(spec));
}

}  // namespace
