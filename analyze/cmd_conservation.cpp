// analyze conservation RUNDIR: drift of energy, momentum, angular momentum and the run's cost
// from RUNDIR/diagnostics.tsv (sph/analysis/conservation.hpp).
#include <memory>
#include <string>

#include "sph/analysis/conservation.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/streams.hpp"

namespace {

sph::app::Subcommand conservation_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "conservation",
      "drift of E_tot (relative to the largest energy term), |p|, |L| and the "
      "cost (wall time, particle-updates per second) from diagnostics.tsv");
  auto dir = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("tsv");
  cmd->add_option("run", *dir, "run folder (or its diagnostics.tsv)")->required();
  cmd->add_option("--format", *format, "tsv or json")
      ->check(CLI::IsMember({"tsv", "json"}))
      ->capture_default_str();
  cmd->callback([=] {
    const auto rep = sph::analysis::conservation_report(*dir);
    sph::io::write_standard_output(*format == "json" ? sph::analysis::format_report_json(rep)
                                                     : sph::analysis::format_report_tsv(rep));
  });
});

}  // namespace
