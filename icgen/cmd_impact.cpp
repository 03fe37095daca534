// icgen impact: two bodies on the two-body Keplerian orbit traced back from contact, in the
// centre-of-mass frame (sph/icgen/impact.hpp for the method, PRODUCT.md for the contract).
#include <array>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sph/app/subcommands.hpp"
#include "sph/core/error.hpp"
#include "sph/eos/material_ids.hpp"
#include "sph/icgen/impact.hpp"
#include "sph/io/snapshot.hpp"

namespace {

struct ImpactArgs {
  std::string target, impactor, output;
  double speed = 0;
  std::string speed_unit = "vesc";
  std::optional<double> angle, impact_parameter;
  double separation = 3.0;
  std::optional<std::vector<double>> target_spin_axis, impactor_spin_axis;
};

sph::app::Subcommand impact_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "impact",
      "two bodies on a collision course: the Keplerian two-body orbit traced back "
      "from contact, centre-of-mass frame (SWIFT snapshot)");
  auto a = std::make_shared<ImpactArgs>();
  cmd->add_option("--target", a->target, "target body snapshot ('-' = standard input)")->required();
  cmd->add_option("--impactor", a->impactor, "impactor body snapshot ('-' = standard input)")
      ->required();
  cmd->add_option("--speed", a->speed, "relative speed at contact")->required();
  cmd->add_option("--speed-unit", a->speed_unit,
                  "vesc: mutual escape speed sqrt(2 G (M_t + M_i) / (R_t + R_i)); kms: km/s")
      ->check(CLI::IsMember({"vesc", "kms"}));
  auto* angle = cmd->add_option("--angle", a->angle,
                                "impact angle at contact, degrees (0 = head on; b = sin angle)");
  auto* bopt = cmd->add_option("--impact-parameter", a->impact_parameter,
                               "b = sin(angle) at contact, in [0, 1] (instead of --angle)");
  angle->excludes(bopt);
  cmd->add_option("--separation", a->separation,
                  "initial distance of the centres in units of R_t + R_i (default 3: tides "
                  "before contact below ~1% of self-gravity, short approach)");
  cmd->add_option(
         "--target-spin-axis", a->target_spin_axis,
         "X,Y,Z: where a spinning target's spin axis points in the impact frame (x: "
         "initial relative velocity; the orbit's angular momentum along -z, so 0,0,-1 spins "
         "with the orbit); the body is turned about its centre of mass")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--impactor-spin-axis", a->impactor_spin_axis,
                  "X,Y,Z: the same for a spinning impactor")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("-o,--output", a->output, "snapshot file, '-' = standard output")->required();
  cmd->callback([a] {
    if (a->target == "-" && a->impactor == "-")
      throw sph::InputError("--target/--impactor", "only one input can be standard input");
    if (!a->angle && !a->impact_parameter)
      throw sph::InputError("--angle",
                            "give the impact angle (--angle DEG, 0 = head on) or "
                            "--impact-parameter B");
    sph::io::ReadOptions read;
    read.check = sph::eos::check_material_ids;
    const sph::io::Snapshot target = sph::io::read_snapshot(a->target, read);
    const sph::io::Snapshot impactor = sph::io::read_snapshot(a->impactor, read);
    sph::icgen::ImpactSetup setup;
    setup.speed = a->speed;
    setup.speed_unit =
        a->speed_unit == "kms" ? sph::icgen::SpeedUnit::kms : sph::icgen::SpeedUnit::vesc;
    setup.angle_deg = a->angle;
    setup.impact_parameter = a->impact_parameter;
    setup.separation = a->separation;
    auto axis = [](const std::optional<std::vector<double>>& v) {
      return v ? std::optional<std::array<double, 3>>({(*v)[0], (*v)[1], (*v)[2]}) : std::nullopt;
    };
    setup.target_spin_axis = axis(a->target_spin_axis);
    setup.impactor_spin_axis = axis(a->impactor_spin_axis);
    const sph::icgen::ImpactResult r = sph::icgen::assemble_impact(target, impactor, setup);
    sph::io::write_snapshot(a->output, r.snapshot);
    const auto& o = r.orbit;
    char line[640];
    std::snprintf(
        line, sizeof line,
        "icgen: impact: M_t = %.6g kg, R_t = %.6g km (%s); M_i = %.6g kg, R_i = %.6g km (%s)\n"
        "icgen: impact: v_esc = %.6g km/s, v_inf = %.6g km/s, v_c = %.6g km/s (%.6g v_esc), "
        "b = %.6g (angle %.4g deg), e = %.6g\n"
        "icgen: impact: start at %.6g km (%.4g (R_t + R_i)), %.6g km/s; contact after "
        "%.6g s; %zu particles\n",
        r.target.mass, r.target.radius / 1e3, r.target.radius_source.c_str(), r.impactor.mass,
        r.impactor.radius / 1e3, r.impactor.radius_source.c_str(), o.v_esc / 1e3, o.v_inf / 1e3,
        o.v_c / 1e3, o.v_c / o.v_esc, o.b, o.angle_deg, o.eccentricity,
        std::hypot(o.r0[0], o.r0[1]) / 1e3, a->separation, o.initial_speed / 1e3, o.contact_time,
        r.snapshot.particles.size());
    std::cerr << line;
  });
});

}  // namespace
