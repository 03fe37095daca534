// The text forms of `icgen profile` layers and thermal specs (sph/icgen/profile_args.hpp,
// profile_thermal.hpp). Exact: parsing has no tolerance, except the 1e-6 slack on fraction
// sums that the header states.
#include <gtest/gtest.h>

#include <string>

#include "sph/core/error.hpp"
#include "sph/icgen/profile_args.hpp"
#include "sph/icgen/profile_thermal.hpp"

namespace {

using namespace sph::icgen;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const sph::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProfileArgs, Thermal) {
  EXPECT_EQ(parse_thermal("isothermal", "--thermal").kind, ThermalKind::isothermal);
  EXPECT_EQ(parse_thermal("adiabatic", "--thermal").kind, ThermalKind::adiabatic);
  const Thermal p = parse_thermal("power=0.5", "--thermal");
  EXPECT_EQ(p.kind, ThermalKind::power_law);
  EXPECT_EQ(p.exponent, 0.5);
  EXPECT_EQ(parse_thermal("power=-1e-1", "--thermal").exponent, -0.1);
  EXPECT_EQ(to_string(p), "power=0.5");
  for (const char* bad : {"", "hot", "power=", "power=x", "power=1x", "power=inf", "Adiabatic"}) {
    const std::string m = message_of([&] { parse_thermal(bad, "--thermal"); });
    EXPECT_NE(m.find("--thermal"), std::string::npos) << bad;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
  }
}

TEST(ProfileArgs, Layers) {
  LayerArg a = parse_layer_arg("iron:0.3", "--layer");
  EXPECT_EQ(a.material_id, 100);
  EXPECT_EQ(*a.mass_fraction, 0.3);
  EXPECT_FALSE(a.thermal);
  a = parse_layer_arg("101:0.5:power=2", "--layer");
  EXPECT_EQ(a.material_id, 101);
  EXPECT_EQ(a.thermal->kind, ThermalKind::power_law);
  EXPECT_EQ(a.thermal->exponent, 2.0);
  a = parse_layer_arg("granite", "--layer");
  EXPECT_FALSE(a.mass_fraction);
  a = parse_layer_arg("granite::adiabatic", "--layer");
  EXPECT_FALSE(a.mass_fraction);
  EXPECT_EQ(a.thermal->kind, ThermalKind::adiabatic);
  a = parse_layer_arg("granite:adiabatic", "--layer");
  EXPECT_FALSE(a.mass_fraction);
  EXPECT_EQ(a.thermal->kind, ThermalKind::adiabatic);

  EXPECT_NE(message_of([] { parse_layer_arg("unobtainium:0.3", "--layer"); })
                .find("unknown material 'unobtainium'"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_layer_arg("iron:1.5", "--layer"); }).find("1.5"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_layer_arg("iron:-0.1", "--layer"); }).find("-0.1"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_layer_arg("iron:0.3:hot", "--layer"); }).find("'hot'"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_layer_arg("iron:x:adiabatic", "--layer"); }).find("'x'"),
            std::string::npos);
  EXPECT_FALSE(message_of([] { parse_layer_arg("iron:0.1:isothermal:4", "--layer"); }).empty());
}

TEST(ProfileArgs, MassFractions) {
  auto layers = [](std::initializer_list<const char*> texts) {
    std::vector<LayerArg> v;
    for (const char* t : texts) v.push_back(parse_layer_arg(t, "--layer"));
    return v;
  };
  auto f = resolve_mass_fractions(layers({"iron:0.3", "granite"}), "--layer");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_DOUBLE_EQ(f[0], 0.3);
  EXPECT_DOUBLE_EQ(f[0] + f[1], 1.0);
  f = resolve_mass_fractions(layers({"iron:0.25", "basalt:0.75"}), "--layer");
  EXPECT_DOUBLE_EQ(f[1], 0.75);
  f = resolve_mass_fractions(layers({"water"}), "--layer");
  EXPECT_EQ(f[0], 1.0);
  EXPECT_NE(message_of([&] { resolve_mass_fractions(layers({"iron:0.8", "granite:0.5"}), "--layer"); })
                .find("sum to 1.3"),
            std::string::npos);
  EXPECT_NE(message_of([&] { resolve_mass_fractions(layers({"iron:0.8", "granite:0.1"}), "--layer"); })
                .find("sum to 0.9"),
            std::string::npos);
  EXPECT_NE(message_of([&] { resolve_mass_fractions(layers({"iron", "granite"}), "--layer"); })
                .find("'iron' has no mass fraction"),
            std::string::npos);
  EXPECT_NE(message_of([&] { resolve_mass_fractions(layers({"iron:1", "granite"}), "--layer"); })
                .find("nothing is left"),
            std::string::npos);
}

}  // namespace
