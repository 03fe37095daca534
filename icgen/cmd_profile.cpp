// icgen profile: a hydrostatic layered body as a CSV table (and a JSON summary), see
// sph/icgen/profile.hpp for the method and PRODUCT.md for the contract.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/profile_check.hpp"
#include "sph/icgen/profile_options.hpp"
#include "sph/icgen/profile_output.hpp"
#include "sph/icgen/spin_profile.hpp"
#include "sph/io/atomic_file.hpp"

namespace {

void emit(const std::string& target, const std::string& text) {
  if (target == "-") {
    std::cout << text << std::flush;
  } else {
    sph::io::write_file_atomically(target, text);
  }
}

sph::app::Subcommand profile_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "profile",
      "hydrostatic layered body: CSV r,m_enc,rho,P,T,u,material_id (SI, centre "
      "first) and an optional JSON summary");
  auto options = std::make_shared<sph::icgen::ProfileOptions>();
  auto output = std::make_shared<std::string>("-");
  auto summary = std::make_shared<std::string>();
  sph::icgen::add_profile_options(*cmd, *options);
  cmd->add_option("-o,--output", *output, "profile CSV, '-' = standard output");
  cmd->add_option("--summary", *summary, "JSON summary file ('-' = standard output)");
  cmd->callback([=] {
    const sph::icgen::ProfileSpec spec = options->spec();
    const sph::icgen::Profile p = sph::icgen::solve_profile(spec);
    for (const auto& w : sph::icgen::profile_warnings(p, spec)) sph::app::warn("icgen", w);
    const auto sp = options->solve_spin(spec, p);
    if (sp) {
      emit(*output, sph::icgen::spin_profile_csv(*sp));
      if (!summary->empty()) emit(*summary, sph::icgen::spin_profile_summary_json(*sp, spec));
      std::cerr << sph::icgen::spin_summary_line(*sp, "icgen: profile");
    } else {
      emit(*output, sph::icgen::profile_csv(p));
      if (!summary->empty()) emit(*summary, sph::icgen::profile_summary_json(p, spec));
    }
    char line[256];
    std::snprintf(line, sizeof line,
                  "icgen: profile: %sM = %.6g kg, R = %.6g km, P_c = %.4g Pa, |m(0)|/M = %.1e "
                  "(tolerance %.1e), %zu rows\n",
                  sp ? "the non-rotating body it starts from: " : "", p.mass, p.radius / 1e3,
                  p.P_center, p.centre_mass_residual, p.tolerance, p.points.size());
    std::cerr << line;
  });
});

}  // namespace
