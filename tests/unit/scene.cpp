// Scenes: absent section = effect off; misspelt sections and keys are errors that list the
// known ones; --set overrides; relative paths resolve from the scene's folder.
#include "sph/scene/scene.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <variant>

#include "sph/core/error.hpp"

namespace sph::scene {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "s.toml", "/scenes", overrides);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scene, AbsentSectionsAreOffAndDefaultsHold) {
  const Scene s = parse_scene("[run]\nt_end = 1.5\nic = \"ic.h5\"\n", "s.toml", "/scenes");
  EXPECT_FALSE(s.hydro);
  EXPECT_FALSE(s.artificial_viscosity);
  EXPECT_FALSE(s.self_gravity);
  EXPECT_FALSE(s.damping);
  EXPECT_FALSE(s.box);
  EXPECT_TRUE(s.effects().empty());
  EXPECT_EQ(s.run.t_end, 1.5);
  EXPECT_EQ(s.run.ic, "/scenes/ic.h5");  // relative to the scene's folder
  EXPECT_EQ(s.run.output_dir, "/scenes/out");
}

TEST(Scene, SectionsParseIntoTypedConfiguration) {
  const Scene s = parse_scene(R"(
[run]
t_end = 2
[box]
periodic = [0.0, 0.0, 0.0]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
[artificial_viscosity]
alpha = 1.5
balsara = false
[self_gravity]
softening = 100.0
gravitational_constant = 1
[damping]
timescale = 500
[materials.0]
gamma = 1.4
)",
                              "s.toml", ".");
  ASSERT_TRUE(s.hydro && s.artificial_viscosity && s.self_gravity && s.damping && s.box);
  EXPECT_EQ(s.hydro->kernel, kernels::KernelType::cubic_spline);
  EXPECT_EQ(s.artificial_viscosity->alpha, 1.5);
  EXPECT_EQ(s.artificial_viscosity->beta, 2.0);
  EXPECT_FALSE(s.artificial_viscosity->balsara);
  EXPECT_FALSE(s.self_gravity->kernel_softening);
  EXPECT_EQ(s.self_gravity->solver.epsilon, 100.0);
  EXPECT_EQ(s.box->periodic[1], 0.0);  // periodic lengths with gravity: PeriodicBoxRefuses...
  ASSERT_EQ(s.materials.count(0), 1u);
  EXPECT_EQ(s.materials.at(0).count("gamma"), 1u);
  EXPECT_EQ(s.effects(),
            (std::vector<std::string>{"hydro", "artificial_viscosity", "self_gravity", "damping"}));
}

// Self-gravity has open boundaries only (no periodic images, no Ewald sum): a periodic box
// with [self_gravity] would mix periodic hydro with open gravity, so the scene is refused,
// naming the file and both sections. Each alone, or a box open on every axis, is accepted.
TEST(Scene, PeriodicBoxRefusesSelfGravity) {
  const std::string run = "[run]\nt_end = 1\n";
  const std::string box = "[box]\nperiodic = [2.0, 0.5, 0.5]\n";
  const std::string gravity = "[self_gravity]\nmode = \"direct\"\n";
  const std::string e = error_of(run + box + gravity);
  EXPECT_EQ(e.rfind("s.toml: [box] periodic with [self_gravity]", 0), 0u) << e;
  EXPECT_THROW(parse_scene(run + box + gravity, "s.toml", "."), InputError);
  // One periodic axis is enough to refuse.
  EXPECT_NE(error_of(run + "[box]\nperiodic = [0, 0, 3]\n" + gravity).find("[self_gravity]"),
            std::string::npos);
  // A --set that makes the box periodic is refused too.
  EXPECT_NE(error_of(run + "[box]\nperiodic = [0, 0, 0]\n" + gravity, {"box.periodic=[1,1,1]"})
                .find("[box] periodic with [self_gravity]"),
            std::string::npos);
  const Scene periodic = parse_scene(run + box, "s.toml", ".");
  ASSERT_TRUE(periodic.box);
  EXPECT_EQ(periodic.box->periodic[1], 0.5);
  EXPECT_TRUE(parse_scene(run + gravity, "s.toml", ".").self_gravity);
  EXPECT_TRUE(
      parse_scene(run + "[box]\nperiodic = [0, 0, 0]\n" + gravity, "s.toml", ".").self_gravity);
}

TEST(Scene, MisspeltSectionOrKeyNamesTheKnownOnes) {
  EXPECT_NE(error_of("[run]\nt_end = 1\n[hydr]\neta = 1\n").find("unknown section [hydr] (known: "),
            std::string::npos);
  const std::string e = error_of("[run]\nt_end = 1\n[hydro]\netaa = 1\n");
  EXPECT_NE(e.find("[hydro] unknown key 'etaa' (known: kernel, eta, cfl"), std::string::npos) << e;
}

TEST(Scene, BadValuesAreNamed) {
  EXPECT_NE(error_of("[run]\nt_end = \"soon\"\n").find("[run] t_end must be a number"),
            std::string::npos);
  EXPECT_NE(error_of("[run]\n").find("[run] t_end is required"), std::string::npos);
  EXPECT_NE(error_of("[run]\nt_end = 1\n[hydro]\nkernel = \"quartic\"\n").find("[hydro] kernel"),
            std::string::npos);
  EXPECT_NE(error_of("[run]\nt_end = 1\n[artificial_viscosity]\n").find("needs [hydro]"),
            std::string::npos);
  // h bounds that no h can meet (issue 25, item 9).
  EXPECT_NE(error_of("[run]\nt_end = 1\n[hydro]\nh_min = 5.0\nh_max = 2.0\n")
                .find("[hydro] h_min (5.0 m) is above h_max (2.0 m)"),
            std::string::npos);
  EXPECT_NE(error_of("[run]\nt_end = 1\n[hydro]\neta = 1e308\n")
                .find("[hydro] eta must be at most 10 (got 1e+308"),
            std::string::npos);
  EXPECT_NE(error_of("[run]\nt_end = 1\n[hydro]\nh_min = -1.0\n")
                .find("[hydro] h_min must not be negative (got -1.0)"),
            std::string::npos);
  const std::string syntax = error_of("[run\nt_end = 1\n");
  EXPECT_NE(syntax.find("not valid TOML"), std::string::npos);
  EXPECT_EQ(syntax.find('\n'), std::string::npos);  // one line
}

// [hydro] density_estimate (physics/hydro/interface.hpp): "standard" by default, "interface"
// on request (also by --set, unquoted), anything else an error naming the key and the choices.
TEST(Scene, DensityEstimateIsTypedAndChecked) {
  const Scene d = parse_scene("[run]\nt_end = 1\n[hydro]\n", "s.toml", ".");
  EXPECT_EQ(d.hydro->density_estimate, DensityEstimate::standard);
  const Scene s =
      parse_scene("[run]\nt_end = 1\n[hydro]\ndensity_estimate = \"interface\"\n", "s.toml", ".");
  EXPECT_EQ(s.hydro->density_estimate, DensityEstimate::interface);
  const Scene o = parse_scene("[run]\nt_end = 1\n[hydro]\n", "s.toml", ".",
                              {"hydro.density_estimate=interface"});
  EXPECT_EQ(o.hydro->density_estimate, DensityEstimate::interface);
  const std::string bad = error_of("[run]\nt_end = 1\n[hydro]\ndensity_estimate = \"sharp\"\n");
  EXPECT_NE(bad.find("s.toml: [hydro] density_estimate must be \"standard\", \"interface\" or "
                     "\"continuity\" (got \"sharp\")"),
            std::string::npos)
      << bad;
  EXPECT_NE(error_of("[run]\nt_end = 1\n[hydro]\ndensity_estimate = 2\n")
                .find("[hydro] density_estimate must be"),
            std::string::npos);
  EXPECT_EQ(std::string(density_estimate_name(DensityEstimate::interface)), "interface");
  EXPECT_THROW(parse_density_estimate("Interface", "x"), InputError);
}

TEST(Scene, SetOverridesAnyEntry) {
  const Scene s = parse_scene("[run]\nt_end = 1\n[hydro]\neta = 1.2\n", "s.toml", ".",
                              {"hydro.eta=1.5", "hydro.kernel=wendland_c4", "run.t_end=3",
                               "self_gravity.opening_angle=0.7", "materials.101.rho0=2700"});
  EXPECT_EQ(s.hydro->eta, 1.5);
  EXPECT_EQ(s.hydro->kernel, kernels::KernelType::wendland_c4);
  EXPECT_EQ(s.run.t_end, 3.0);
  ASSERT_TRUE(s.self_gravity);
  EXPECT_EQ(s.self_gravity->solver.theta, 0.7);
  // Typed: the number itself, not its text.
  EXPECT_EQ(std::get<double>(s.materials.at(101).at("rho0")), 2700.0);
  EXPECT_THROW(parse_scene("[run]\nt_end = 1\n", "s", ".", {"hydr.eta=1"}), UsageError);
  EXPECT_THROW(parse_scene("[run]\nt_end = 1\n", "s", ".", {"hydro.etaa=1"}), UsageError);
  EXPECT_THROW(parse_scene("[run]\nt_end = 1\n", "s", ".", {"hydro"}), UsageError);
}

TEST(Scene, PeakPressureTrackingIsOffUnlessAskedAndNeedsHydro) {
  EXPECT_FALSE(parse_scene("[run]\nt_end = 1\n[hydro]\n", "s.toml", ".").run.track_peak_pressure);
  EXPECT_TRUE(parse_scene("[run]\nt_end = 1\ntrack_peak_pressure = true\n[hydro]\n", "s.toml", ".")
                  .run.track_peak_pressure);
  EXPECT_TRUE(
      parse_scene("[run]\nt_end = 1\n[hydro]\n", "s.toml", ".", {"run.track_peak_pressure=true"})
          .run.track_peak_pressure);
  EXPECT_NE(error_of("[run]\nt_end = 1\ntrack_peak_pressure = true\n")
                .find("[run] track_peak_pressure needs [hydro]"),
            std::string::npos);
  EXPECT_NE(error_of("[run]\nt_end = 1\ntrack_peak_pressure = 1\n[hydro]\n")
                .find("[run] track_peak_pressure must be true or false"),
            std::string::npos);
}

}  // namespace
}  // namespace sph::scene

// Material overrides and the parameter record keep every digit: the overrides went through
// toml11's 6-digit text before (gamma = 1.6666666666666667 ran as 1.66667).
namespace sph::scene {
namespace {
TEST(Scene, FloatsKeepEveryDigit) {
  const Scene s = parse_scene(
      "[run]\nt_end = 0.1\n[hydro]\neta = 1.2348\n[materials.0]\ngamma = 1.6666666666666667\n",
      "s.toml", ".");
  EXPECT_EQ(std::get<double>(s.materials.at(0).at("gamma")), 1.6666666666666667);
  bool recorded = false;
  for (const auto& [k, v] : s.parameters)
    if (k == "materials.0:gamma") {
      recorded = true;
      EXPECT_EQ(std::strtod(v.c_str(), nullptr), 1.6666666666666667) << v;
    }
  EXPECT_TRUE(recorded);
  for (const auto& [k, v] : s.parameters)
    if (k == "hydro:eta") {
      EXPECT_EQ(v, "1.2348");
    }
}
}  // namespace
}  // namespace sph::scene

namespace sph::scene {
namespace {
// The allowed values each integer key declares are what its error names.
TEST(Scene, IntegerKeysNameTheirAllowedValues) {
  auto error = [](const std::string& text) -> std::string {
    try {
      parse_scene(text, "s.toml", ".");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error("[run]\nt_end = 1\ndimension = 4\n").find("dimension must be 1, 2 or 3 (got 4)"),
            std::string::npos);
  EXPECT_NE(
      error("[run]\nt_end = 1\nmax_steps = -2\n").find("max_steps must be at least 0 (got -2)"),
      std::string::npos);
}
}  // namespace
}  // namespace sph::scene
