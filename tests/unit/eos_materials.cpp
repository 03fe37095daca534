// The material table: built-ins by ID, user materials from a scene's key/values, the
// hot-loop lookup, ideal gas.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/eos/material_data.hpp"
#include "sph/eos/materials.hpp"

using sph::eos::Materials;

// Ideal gas ID 0: P = (gamma - 1) rho u, c^2 = gamma (gamma - 1) u with gamma = 5/3; T = u/c_v
// with c_v = k_B/((gamma - 1) mu m_u), mu = 1. Exact to rounding (1e-14 relative).
TEST(EosMaterials, IdealGasDefaults) {
  const auto m = Materials::with_builtins();
  const double rho = 2.0, u = 3.0;
  const auto s = m.state(0, rho, u);
  EXPECT_NEAR(s.P, 2.0 / 3.0 * rho * u, 1e-14 * s.P);
  EXPECT_NEAR(s.c, std::sqrt(5.0 / 3.0 * 2.0 / 3.0 * u), 1e-14 * s.c);
  const double cv = sph::constants::k_B / (2.0 / 3.0 * sph::constants::atomic_mass);
  EXPECT_NEAR(m.temperature(0, rho, 1e6), 1e6 / cv, 1e-12 * 1e6 / cv);
  // Entropy constant on the adiabat u ~ rho^(gamma - 1).
  EXPECT_NEAR(m.entropy(0, 1.0, 1e6), m.entropy(0, 8.0, 1e6 * 4.0),
              1e-9 * std::fabs(m.entropy(0, 1.0, 1e6)));
  EXPECT_NEAR(m.density(0, s.P, m.temperature(0, rho, u)), rho, 1e-12 * rho);
  EXPECT_TRUE(std::isnan(m.reference_density(0)));
}

// [materials.0] gamma = 1.4 overrides the built-in gas (PRODUCT.md scene example).
TEST(EosMaterials, SceneOverridesBuiltIn) {
  auto m = Materials::with_builtins();
  m.configure(0, {{"gamma", 1.4}}, "scene.toml [materials.0]");
  EXPECT_NEAR(m.pressure(0, 2.0, 3.0), 0.4 * 6.0, 1e-14);
  // A string value that is a number (from --set) works too; tension allowed for granite.
  m.configure(101, {{"P_min", std::string("-1e9")}}, "--set materials.101.P_min");
  EXPECT_LT(m.pressure(101, 0.9 * 2680, 1e3), 0.0);
  EXPECT_GE(m.pressure(101, 0.9 * 2680, 1e3), -1e9);
  EXPECT_EQ(m.material(101).tillotson.rho0, 2680);
}

TEST(EosMaterials, CustomTillotsonFromKeys) {
  Materials m;
  sph::eos::MaterialKeys k = {{"eos", std::string("tillotson")},
                              {"name", std::string("my_rock")},
                              {"rho0", 2700.0},
                              {"a", 0.5},
                              {"b", 1.5},
                              {"A", 2.67e10},
                              {"B", 2.67e10},
                              {"E0", 4.87e8},
                              {"E_iv", 4.72e6},
                              {"E_cv", 1.82e7},
                              {"alpha", 5.0},
                              {"beta", 5.0},
                              {"c_v", 790.0}};
  m.configure(901, k, "scene.toml [materials.901]");
  const auto ref = Materials::with_builtins();
  EXPECT_DOUBLE_EQ(m.pressure(901, 3000, 1e6), ref.pressure(103, 3000, 1e6));
  EXPECT_EQ(m.material(901).name, "my_rock");
  // Preset: Benz & Asphaug ice.
  m.configure(902, {{"preset", std::string("ice_benz_asphaug_1999")}}, "scene");
  EXPECT_EQ(m.reference_density(902), 917);
}

TEST(EosMaterials, BadKeysGiveInputErrors) {
  Materials m = Materials::with_builtins();
  auto msg = [&](std::int64_t id, const sph::eos::MaterialKeys& k) -> std::string {
    try {
      m.configure(id, k, "scene.toml [materials]");
    } catch (const sph::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(msg(0, {{"gama", 1.4}}).find("unknown key 'gama'"), std::string::npos);
  EXPECT_NE(msg(0, {{"gamma", std::string("x")}}).find("expected a number"), std::string::npos);
  EXPECT_NE(msg(0, {{"gamma", 0.9}}).find("gamma"), std::string::npos);
  // Non-finite values pass no range check silently: inf > 1 passed gamma's (issue 25, found
  // by unit/fuzz_readers.cpp).
  EXPECT_NE(msg(0, {{"gamma", INFINITY}}).find("key 'gamma': expected a finite number"),
            std::string::npos);
  EXPECT_NE(msg(103, {{"A", std::string("inf")}}).find("key 'A': expected a finite number"),
            std::string::npos);
  EXPECT_NE(msg(903, {{"eos", std::string("tillotson")}, {"rho0", 1.0}}).find("missing key"),
            std::string::npos);
  EXPECT_NE(msg(904, {{"gamma", 1.4}}).find("not built in"), std::string::npos);
  EXPECT_NE(msg(905, {{"eos", std::string("magic")}}).find("unknown equation of state"),
            std::string::npos);
  EXPECT_NE(msg(400, {{"table", std::string("/nonexistent/t.txt")}}).find("cannot open"),
            std::string::npos);
  EXPECT_THROW(m.add_builtin(400), sph::InputError);
}

// Unknown IDs: NaN in the hot path (no throw inside parallel loops); require() names them.
TEST(EosMaterials, UnknownIds) {
  const auto m = Materials::with_builtins();
  EXPECT_TRUE(std::isnan(m.state(999, 1.0, 1.0).P));
  EXPECT_TRUE(std::isnan(m.state(-1, 1.0, 1.0).P));
  EXPECT_TRUE(std::isnan(m.state(123456, 1.0, 1.0).c));
  const std::vector<std::int64_t> ids{0, 101, 400};
  try {
    m.require(ids, "ic.h5");
    FAIL();
  } catch (const sph::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("400"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ic.h5"), std::string::npos);
  }
  EXPECT_EQ(m.ids(), (std::vector<std::int64_t>{0, 100, 101, 102, 103, 104}));
}

// Each built-in names its source.
TEST(EosMaterials, BuiltInsCarrySources) {
  for (const auto& mat : sph::eos::builtin_materials()) EXPECT_FALSE(mat.source.empty()) << mat.id;
  EXPECT_NE(sph::eos::find_builtin_material(104)->source.find("SWIFT"), std::string::npos);
}
