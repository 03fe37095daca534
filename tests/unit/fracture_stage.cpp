// [fracture]'s stage (sph/physics/fracture/fracture.hpp) and flaw seeding by material
// (seeding.hpp), issue 21, on hand-made particles whose answers follow from the formulas of
// Benz & Asphaug (1994, 1995):
// - the activated-flaw count is the number of thresholds at or below eps = sigma_max / E
//   (exact: integer counts of the stored thresholds), and it never falls;
// - the damage rate is n_act 0.4 c_L / H with c_L = sqrt(c^2 + 4 G (1 - D) / (3 rho)) and
//   H = gamma h (1e-14: the same formula evaluated in another order);
// - D^(1/3) is held at (n_act / n_flaws)^(1/3); tension is scaled by (1 - D), compression not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/eos/materials.hpp"
#include "sph/physics/fracture/damage.hpp"
#include "sph/physics/fracture/fracture.hpp"
#include "sph/physics/fracture/seeding.hpp"
#include "sph/physics/strength/solid_materials.hpp"

namespace {

using sph::Field;
using sph::Particles;
namespace phys = sph::physics;

constexpr std::int64_t kBasalt = 103, kIron = 100;  // SWIFT's Tillotson IDs (eos/material_data)
constexpr double kGamma = 1.936492;                 // Wendland C2 support / h in 3D

struct Stage {
  sph::eos::Materials materials = sph::eos::Materials::with_builtins();
  phys::StrengthConfig strength;
  phys::FractureConfig fracture;
  phys::SolidMaterials solids{materials, {kIron, kBasalt}, strength, "test"};
};

// n particles of basalt at rho = 2700, c = 3145 m/s, h = 1 m, P as given, S = 0, no damage;
// particle i's flaws: the thresholds listed for it.
Particles particles(const std::vector<double>& P, const std::vector<std::vector<double>>& flaws) {
  Particles p(P.size());
  for (Field f : {Field::density, Field::pressure, Field::sound_speed, Field::smoothing_length,
                  Field::material_id, Field::particle_id, Field::mass, Field::deviatoric_stress})
    p.require(f);
  for (Field f : phys::fracture_fields) p.require(f);
  std::vector<double> pool;
  for (std::size_t i = 0; i < P.size(); ++i) {
    p.real(Field::density)[i] = 2700;
    p.real(Field::pressure)[i] = P[i];
    p.real(Field::sound_speed)[i] = 3145;
    p.real(Field::smoothing_length)[i] = 1;
    p.real(Field::mass)[i] = 2700;
    p.integer(Field::material_id)[i] = kBasalt;
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
    p.integer(Field::first_flaw_index)[i] = static_cast<std::int64_t>(pool.size());
    p.integer(Field::flaw_count)[i] = static_cast<std::int64_t>(flaws[i].size());
    pool.insert(pool.end(), flaws[i].begin(), flaws[i].end());
  }
  p.assign_pool(Field::activation_thresholds, std::move(pool));
  return p;
}

double young(const Particles& p, std::size_t i, double G) {
  const double rho = p.real(Field::density)[i], c = p.real(Field::sound_speed)[i];
  return phys::fracture::young_modulus(rho * c * c, G);
}

TEST(FractureStage, CountsActivatedFlawsAndGrowsDamageAtTheCrackSpeed) {
  Stage s;
  const double G = s.materials.material(kBasalt).solid.shear_modulus;
  // Hydrostatic tension P = -10 MPa: sigma_max = 10 MPa, eps = 1e7 / E.
  Particles p = particles({-1e7, -1e7, 5e7}, {{1e-5, 1e-4, 1e-3, 2e-3},  // two below eps
                                              {1e-2},                    // none
                                              {1e-9}});                  // compressed: none
  const double eps = 1e7 / young(p, 0, G);
  ASSERT_GT(eps, 1e-4);
  ASSERT_LT(eps, 1e-3);
  std::vector<double> dt(3);
  const auto stats = phys::compute_fracture(p, s.solids, s.strength, s.fracture, kGamma, {}, dt);
  EXPECT_EQ(stats.damaging, 1u);
  const auto n_act = std::as_const(p).integer(Field::active_flaw_count);
  EXPECT_EQ(n_act[0], 2);
  EXPECT_EQ(n_act[1], 0);
  EXPECT_EQ(n_act[2], 0);
  const double cL = std::sqrt(3145.0 * 3145.0 + 4 * G / (3 * 2700.0));
  const double rate = 2 * 0.4 * cL / kGamma;
  EXPECT_NEAR(p.real(Field::damage_cuberoot_rate)[0], rate, 1e-14 * rate);
  EXPECT_EQ(p.real(Field::damage_cuberoot_rate)[1], 0.0);
  EXPECT_NEAR(dt[0], s.fracture.damage_change / rate, 1e-14 * dt[0]);
  EXPECT_EQ(dt[1], std::numeric_limits<double>::infinity());

  // Unloaded: the two flaws stay active and the crack keeps growing (BA94: an activated crack
  // grows at c_g), at the damaged c_L once D > 0.
  p.real(Field::pressure)[0] = 0;
  p.real(Field::damage_cuberoot)[0] = 0.5;
  phys::limit_damage(p, Field::damage_cuberoot);
  const double D = p.real(Field::damage)[0];
  EXPECT_DOUBLE_EQ(D, 0.125);
  phys::compute_fracture(p, s.solids, s.strength, s.fracture, kGamma, {}, dt);
  EXPECT_EQ(n_act[0], 2);
  const double cL_damaged = std::sqrt(3145.0 * 3145.0 + 4 * G * (1 - D) / (3 * 2700.0));
  EXPECT_NEAR(p.real(Field::damage_cuberoot_rate)[0], 2 * 0.4 * cL_damaged / kGamma, 1e-14 * rate);
}

TEST(FractureStage, DamageIsCappedByTheActiveFractionAndStopsThere) {
  Stage s;
  Particles p = particles({-1e7}, {{1e-9, 1e-8, 1.0, 2.0}});
  std::vector<double> dt(1);
  phys::compute_fracture(p, s.solids, s.strength, s.fracture, kGamma, {}, dt);
  ASSERT_EQ(p.integer(Field::active_flaw_count)[0], 2);
  // A kick past the cap (n_act / n_flaws = 1/2) comes back to it; the half-step copy too.
  p.real(Field::damage_cuberoot)[0] = 0.9;
  p.real(Field::damage_cuberoot_half)[0] = 0.95;
  phys::limit_damage(p, Field::damage_cuberoot);
  phys::limit_damage(p, Field::damage_cuberoot_half);
  EXPECT_DOUBLE_EQ(p.real(Field::damage_cuberoot)[0], std::cbrt(0.5));
  EXPECT_DOUBLE_EQ(p.real(Field::damage_cuberoot_half)[0], std::cbrt(0.5));
  EXPECT_NEAR(p.real(Field::damage)[0], 0.5, 1e-15);
  // At the cap nothing grows and the step is free.
  phys::compute_fracture(p, s.solids, s.strength, s.fracture, kGamma, {}, dt);
  EXPECT_EQ(p.real(Field::damage_cuberoot_rate)[0], 0.0);
  EXPECT_EQ(dt[0], std::numeric_limits<double>::infinity());
  // Negative values (a kick of a negative rate cannot occur, but a hand-made IC can) go to 0.
  p.real(Field::damage_cuberoot)[0] = -0.1;
  phys::limit_damage(p, Field::damage_cuberoot);
  EXPECT_EQ(p.real(Field::damage)[0], 0.0);
}

TEST(FractureStage, DamageTakesTensionNotCompression) {
  Particles p = particles({-1e7, 3e7, -2e6}, {{1e-3}, {1e-3}, {1e-3}});
  p.real(Field::damage)[0] = 0.25;
  p.real(Field::damage)[1] = 0.25;
  p.real(Field::damage)[2] = 1.0;
  phys::damage_pressure(p);
  EXPECT_EQ(p.real(Field::pressure)[0], -0.75e7);
  EXPECT_EQ(p.real(Field::pressure)[1], 3e7);
  EXPECT_EQ(p.real(Field::pressure)[2], 0.0);  // fully damaged: the P >= 0 floor
  EXPECT_EQ(phys::stress_damage_factor(phys::YieldModel::von_mises, 0.25), 0.75);
  EXPECT_EQ(phys::stress_damage_factor(phys::YieldModel::collins, 0.25), 1.0);
}

TEST(FractureStage, DamagedStrainIsTheStressOverTheDamagedModulus) {
  // BA95: eps = sigma_max / ((1 - D) E), sigma the stress the damaged particle carries. With
  // D = 0.5 a von Mises solid's S is halved and its tension is halved by damage_pressure:
  // eps is unchanged by the damage, so no further flaw activates.
  Stage s;
  const double G = s.materials.material(kBasalt).solid.shear_modulus;
  Particles p = particles({-1e7}, {{1e-9, 1.0}});
  const double E = young(p, 0, G);
  std::vector<double> flaws_at{0.99 * 1e7 / E, 1.01 * 1e7 / E};
  p.assign_pool(Field::activation_thresholds, flaws_at);
  p.real(Field::damage_cuberoot)[0] = std::cbrt(0.5);
  p.integer(Field::active_flaw_count)[0] = 1;
  phys::limit_damage(p, Field::damage_cuberoot);
  phys::damage_pressure(p);  // P = -5 MPa
  std::vector<double> dt(1);
  phys::compute_fracture(p, s.solids, s.strength, s.fracture, kGamma, {}, dt);
  EXPECT_EQ(p.integer(Field::active_flaw_count)[0], 1);
}

TEST(FractureStage, InactiveParticlesKeepTheirRates) {
  Stage s;
  Particles p = particles({-1e7, -1e7}, {{1e-9}, {1e-9}});
  p.real(Field::damage_cuberoot_rate)[1] = 42;
  const std::vector<std::uint8_t> active{1, 0};
  phys::compute_fracture(p, s.solids, s.strength, s.fracture, kGamma, active, {});
  EXPECT_GT(p.real(Field::damage_cuberoot_rate)[0], 0);
  EXPECT_EQ(p.real(Field::damage_cuberoot_rate)[1], 42);
  EXPECT_EQ(p.integer(Field::active_flaw_count)[1], 0);
}

// ---- seeding by material ------------------------------------------------------------------

Particles mixed_body(std::size_t n) {
  Particles p(n);
  for (Field f : {Field::mass, Field::density, Field::material_id, Field::particle_id})
    p.require(f);
  for (std::size_t i = 0; i < n; ++i) {
    p.real(Field::mass)[i] = 2700.0 * (1.0 + 0.1 * static_cast<double>(i % 3));
    p.real(Field::density)[i] = 2700;
    p.integer(Field::material_id)[i] = i % 4 == 0 ? kIron : kBasalt;
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(1000 + 7 * i);
  }
  return p;
}

std::map<std::int64_t, std::vector<double>> flaws_by_id(const Particles& p) {
  std::map<std::int64_t, std::vector<double>> out;
  const auto pool = p.pool(Field::activation_thresholds);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto first = static_cast<std::size_t>(p.integer(Field::first_flaw_index)[i]);
    const auto count = static_cast<std::size_t>(p.integer(Field::flaw_count)[i]);
    out[p.integer(Field::particle_id)[i]] =
        std::vector<double>(pool.begin() + first, pool.begin() + first + count);
  }
  return out;
}

TEST(FractureSeeding, BrittleMaterialsOnlyPerMaterialTotals) {
  const auto materials = sph::eos::Materials::with_builtins();
  Particles p = mixed_body(400);
  const std::size_t total = phys::fracture::seed_flaws_by_material(p, materials, 7, "test");
  std::size_t basalt = 0, flawed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = p.integer(Field::flaw_count)[i];
    if (p.integer(Field::material_id)[i] == kIron) {
      EXPECT_EQ(c, 0) << "iron is ductile: no flaws";
    } else {
      ++basalt;
      EXPECT_GE(c, 1);
      flawed += static_cast<std::size_t>(c);
    }
  }
  EXPECT_EQ(flawed, total);
  EXPECT_EQ(p.pool(Field::activation_thresholds).size(), total);
  // ceil(N ln N) draws plus one per particle they left bare (fracture_flaws.cpp: <= +20).
  const auto N = static_cast<double>(basalt);
  const auto draws = static_cast<std::size_t>(std::ceil(N * std::log(N)));
  EXPECT_GE(total, draws);
  EXPECT_LE(total, draws + 20);
}

TEST(FractureSeeding, FlawsFollowParticleIdsNotFileOrder) {
  const auto materials = sph::eos::Materials::with_builtins();
  Particles a = mixed_body(300), b = mixed_body(300);
  std::vector<std::size_t> order(300);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 17, order.end());
  b.permute(order);
  phys::fracture::seed_flaws_by_material(a, materials, 3, "test");
  phys::fracture::seed_flaws_by_material(b, materials, 3, "test");
  EXPECT_EQ(flaws_by_id(a), flaws_by_id(b));
  Particles c = mixed_body(300);
  phys::fracture::seed_flaws_by_material(c, materials, 4, "test");
  EXPECT_NE(flaws_by_id(a), flaws_by_id(c));
  EXPECT_NE(phys::fracture::material_seed(3, kBasalt), phys::fracture::material_seed(3, 104));
}

TEST(FractureSeeding, MissingDensityFallsBackToTheReferenceDensity) {
  const auto materials = sph::eos::Materials::with_builtins();
  Particles a = mixed_body(100), b = mixed_body(100);
  b.release(Field::density);  // basalt's rho0 is 2700: the same volumes
  phys::fracture::seed_flaws_by_material(a, materials, 1, "test");
  phys::fracture::seed_flaws_by_material(b, materials, 1, "test");
  EXPECT_EQ(flaws_by_id(a), flaws_by_id(b));
}

TEST(FractureSeeding, OneWeibullConstantWithoutTheOtherIsRefused) {
  auto materials = sph::eos::Materials::with_builtins();
  sph::eos::Material basalt = materials.material(kBasalt);
  basalt.solid.weibull_m = sph::eos::SolidParams::unset;
  materials.add(basalt);
  Particles p = mixed_body(50);
  try {
    phys::fracture::seed_flaws_by_material(p, materials, 1, "scene.toml [fracture]");
    FAIL() << "a solid with weibull_k but no weibull_m was seeded";
  } catch (const sph::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scene.toml [fracture]"), std::string::npos) << m;
    EXPECT_NE(m.find("material 103"), std::string::npos) << m;
    EXPECT_NE(m.find("no weibull_m"), std::string::npos) << m;
  }
}

}  // namespace
