// Hydrostatic profiles with the real materials (sph/eos Tillotson, via profile_materials.hpp).
// Tolerances and their basis are stated per test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/core/constants.hpp"
#include "sph/eos/materials.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/eos/sesame_table.hpp"
#include "sph/icgen/profile_materials.hpp"
#include "sph/icgen/profile_options.hpp"

namespace {

using namespace sph::icgen;
namespace constants = sph::constants;

ProfileSpec mars_spec(Thermal mantle, Thermal core = {}) {
  ProfileSpec spec;
  spec.layers = {ProfileLayer{builtin_layer_eos(100, "iron"), 0.3, core},
                 ProfileLayer{builtin_layer_eos(101, "granite"), 0.7, mantle}};
  spec.mass = 0.107 * constants::earth_mass;
  spec.surface_pressure = 1e5;
  spec.surface_temperature = 300;
  return spec;
}

/// Checks at the core-mantle boundary: two rows at one radius, P and T continuous (the same
/// numbers: the inner layer starts from the outer one's end state), rho jumps up inward.
void expect_sharp_boundary(const Profile& p) {
  int jumps = 0;
  for (std::size_t i = 1; i < p.points.size(); ++i) {
    const auto &a = p.points[i - 1], &b = p.points[i];
    ASSERT_LE(a.r, b.r);
    if (a.layer == b.layer) continue;
    ++jumps;
    EXPECT_EQ(a.r, b.r);
    EXPECT_EQ(a.P, b.P);
    EXPECT_EQ(a.T, b.T);
    EXPECT_EQ(a.material_id, 100);
    EXPECT_EQ(b.material_id, 101);
    EXPECT_GT(a.rho, 2.0 * b.rho);  // iron (rho0 7800) against granite (2680)
    EXPECT_EQ(a.r, p.layer_radii[0]);
    EXPECT_EQ(a.P, p.P_boundaries[0]);
  }
  EXPECT_EQ(jumps, 1);
}

double simpson_mass_error(const Profile& p) {
  double enclosed = 0, worst = 0;
  for (std::size_t i = 0; i < p.points.size();) {
    std::size_t j = i;
    while (j + 1 < p.points.size() && p.points[j + 1].layer == p.points[i].layer) ++j;
    const double h = (p.points[j].r - p.points[i].r) / static_cast<double>(j - i);
    double s = 0;
    for (std::size_t k = i; k <= j; ++k) {
      const double w = (k == i || k == j) ? 1.0 : ((k - i) % 2 ? 4.0 : 2.0);
      s += w * 4 * constants::pi * p.points[k].r * p.points[k].r * p.points[k].rho;
    }
    enclosed += s * h / 3;
    worst = std::max(worst, std::abs(enclosed - p.points[j].m) / p.mass);
    i = j + 1;
  }
  return worst;
}

TEST(ProfileMaterials, MarsIronGraniteRadius) {
  const Profile p = solve_profile(mars_spec({}));
  std::printf("measured: Mars-mass iron/granite isothermal 300 K: R = %.1f km (Mars %.1f km, "
              "%+.2f%%), CMB %.1f km, P_c = %.4g Pa, I/MR^2 = %.4f, |m(0)|/M = %.1e\n",
              p.radius / 1e3, constants::mars_radius / 1e3,
              100 * (p.radius / constants::mars_radius - 1), p.layer_radii[0] / 1e3, p.P_center,
              p.moment_of_inertia_factor, p.centre_mass_residual);
  // 3%: the body is Mars' mass but not Mars' make-up. Tillotson granite (rho0 = 2680 kg/m^3)
  // is ~20% lighter than Mars' mantle (~3500) and Tillotson iron (7800) denser than Mars'
  // sulphur-rich core (~6000-7000), and the 30% core is above Mars' ~20-25%; these offset
  // to about 1% in R (R ~ V^(1/3): a 5% volume error is 1.7% in R); 3% leaves room for the
  // thermal profile (isothermal 300 K here; adiabatic gives +0.5%, see below).
  EXPECT_LT(std::abs(p.radius / constants::mars_radius - 1), 0.03);
  expect_sharp_boundary(p);
  EXPECT_LE(p.centre_mass_residual, 1e-6);
  EXPECT_LT(simpson_mass_error(p), 1e-6);
  // A centrally condensed body: I/(M R^2) below the uniform sphere's 0.4.
  EXPECT_LT(p.moment_of_inertia_factor, 0.4);
  EXPECT_GT(p.moment_of_inertia_factor, 0.25);
}

TEST(ProfileMaterials, RadiusGivenRoundTrip) {
  const Profile a = solve_profile(mars_spec({}));
  ProfileSpec spec = mars_spec({});
  spec.mass.reset();
  spec.radius = a.radius;
  const Profile b = solve_profile(spec);
  // Root tolerance 1e-6 in |m(0)|/M on both solves; dM/M = 3 dR/R near the root.
  EXPECT_LT(std::abs(b.mass / a.mass - 1), 3e-6);
  EXPECT_LT(std::abs(b.layer_radii[0] / a.layer_radii[0] - 1), 3e-6);
}

TEST(ProfileMaterials, AdiabaticTillotsonFollowsTheIsentrope) {
  const Profile p = solve_profile(mars_spec({ThermalKind::adiabatic, 0}, {ThermalKind::adiabatic, 0}));
  expect_sharp_boundary(p);
  EXPECT_LT(simpson_mass_error(p), 1e-6);
  // Independent check of the adiabat (dT/dP from the cold curve here) against the EOS's own
  // adiabat u(rho) from du = P/rho^2 drho (sph/eos, GSL ODE), from each layer's top.
  const auto mats = sph::eos::Materials::with_builtins();
  double worst = 0;
  for (int layer = 0; layer < 2; ++layer) {
    const ProfilePoint* top = nullptr;
    for (auto it = p.points.rbegin(); it != p.points.rend(); ++it)
      if (it->layer == layer) {
        top = &*it;
        break;
      }
    ASSERT_NE(top, nullptr);
    for (const auto& q : p.points) {
      if (q.layer != layer) continue;
      const double u = mats.internal_energy_on_adiabat(q.material_id, top->rho, top->u, q.rho);
      worst = std::max(worst, std::abs(q.u - u) / u);
    }
  }
  std::printf("measured: adiabatic Mars: R = %.1f km, T_cmb = %.1f K, T_c = %.1f K, "
              "max |u - u_adiabat|/u = %.2e\n",
              p.radius / 1e3, p.T_boundaries[0], p.T_center, worst);
  // 1e-6: the two integrations (ODE tolerances 1e-10 here, 1e-12 relative in the EOS's
  // adiabat) and the 1e-6 relative finite-difference steps of dT/dP agree far better than this;
  // 1e-6 of u is ~1e-3 K.
  EXPECT_LT(worst, 1e-6);
  // Compression heats: T rises inward from 300 K.
  EXPECT_GT(p.T_boundaries[0], 300.0);
  EXPECT_GT(p.T_center, p.T_boundaries[0]);
}

TEST(ProfileMaterials, PowerLawKFixedAtLayerTop) {
  const double a = 1.0;
  const Profile p = solve_profile(mars_spec({ThermalKind::power_law, a}));
  const ProfilePoint& top = p.points.back();
  EXPECT_EQ(top.T, 300.0);
  double worst = 0;
  for (const auto& q : p.points)
    if (q.layer == 1) worst = std::max(worst, std::abs(q.T - 300 * std::pow(q.rho / top.rho, a)) / q.T);
  // 1e-12: the power law is solved algebraically at every row (secant to 1e-13 in ln rho).
  EXPECT_LT(worst, 1e-12);
  // The core is isothermal at the mantle's bottom temperature (T continuous).
  EXPECT_EQ(p.T_center, p.T_boundaries[0]);
  EXPECT_GT(p.T_center, 300.0);
}

TEST(ProfileMaterials, TabulatedMaterialThroughTheCommandLineOptions) {
  // A SESAME-style table made from Tillotson granite (u = u_cold + c_v T, P from sph/eos),
  // given as `--eos-table sesame_basalt=PATH` (ID 301 standing in for a tabulated material):
  // the profile must match the Tillotson granite profile to the table's interpolation error.
  // Grid: 321 densities log-spaced over [2000, 8000] kg/m^3 (h = ln 4 / 320 = 4.3e-3) and 161
  // temperatures over [1, 1e4] K (h_T = 0.058 in ln T); bilinear error ~h^2/8 ~ 2e-6 in the
  // smooth compressed region, but first order (~h_T / 10 ~ 1e-3 at most) across the Tillotson
  // branch switch at rho0 and where cold-side queries are clamped (sesame_table.hpp): 1e-4
  // in R (an integral over the body), 1e-3 in P_c and T_c (measured: 1e-5, 1e-4 to 3e-4,
  // 3e-4).
  const auto mats = sph::eos::Materials::with_builtins();
  std::vector<double> rho, T, u, P, c, s;
  for (int i = 0; i < 321; ++i) rho.push_back(2000.0 * std::pow(4.0, i / 320.0));
  for (int j = 0; j < 161; ++j) T.push_back(std::pow(1e4, j / 160.0));
  for (double r : rho)
    for (double t : T) {
      const double uu = mats.internal_energy(101, r, t);
      const auto st = mats.state(101, r, uu);
      u.push_back(uu);
      P.push_back(st.P);
      c.push_back(st.c);
      s.push_back(0.0);  // no entropy column: adiabats from du = P/rho^2 drho
    }
  const auto path = (std::filesystem::temp_directory_path() /
                     ("profile_granite_table_" + std::to_string(::getpid()) + ".txt"))
                        .string();
  sph::eos::write_sesame_table(path, "granite_table", rho, T, u, P, c, s);

  for (const char* thermal : {"isothermal", "adiabatic"}) {
    ProfileOptions o;
    o.mass = 0.107;
    o.thermal = thermal;
    o.layers = {"iron:0.3", "sesame_basalt"};
    o.tables = {"sesame_basalt=" + path};
    const auto t0 = std::chrono::steady_clock::now();
    const Profile table = solve_profile(o.spec());
    std::printf("measured: table profile (%s) took %.2f s\n", thermal,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    o.layers = {"iron:0.3", "granite"};
    o.tables.clear();
    const Profile tillotson = solve_profile(o.spec());
    std::printf("measured: table vs Tillotson granite mantle (%s): dR/R = %.1e, dP_c/P_c = %.1e, "
                "T_c %.1f vs %.1f K\n",
                thermal, std::abs(table.radius / tillotson.radius - 1),
                std::abs(table.P_center / tillotson.P_center - 1), table.T_center,
                tillotson.T_center);
    EXPECT_EQ(table.material_ids[1], 301);
    EXPECT_LT(std::abs(table.radius / tillotson.radius - 1), 1e-4) << thermal;
    EXPECT_LT(std::abs(table.P_center / tillotson.P_center - 1), 1e-3) << thermal;
    EXPECT_LT(std::abs(table.T_center / tillotson.T_center - 1), 1e-3) << thermal;
  }
  std::filesystem::remove(path);
}

}  // namespace
