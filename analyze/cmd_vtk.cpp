// analyze vtk DIR|snap.h5... -o run.pvd: ParaView export (sph/analysis/vtk_export.hpp).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sph/analysis/run_files.hpp"
#include "sph/analysis/vtk_export.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/core/error.hpp"

namespace {

sph::app::Subcommand vtk_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "vtk",
      "ParaView export: one .vtu per snapshot (VTK XML, binary, compressed) and a .pvd "
      "time series; a folder means all its snapshot_NNNN.h5 in order");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>();
  cmd->add_option("inputs", *inputs, "run folder(s) or snapshot file(s), '-' = standard input")
      ->required();
  cmd->add_option("-o,--output", *output,
                  "the .pvd collection; .vtu files go beside it as "
                  "<stem>_NNNN.vtu")
      ->required();
  cmd->callback([=] {
    if (output->size() < 4 || output->substr(output->size() - 4) != ".pvd")
      throw sph::UsageError("--output must end in .pvd: " + *output);
    const auto files = sph::analysis::snapshot_paths(*inputs);
    const auto entries = sph::analysis::export_run(files, *output);
    std::cerr << "analyze: vtk: wrote " << entries.size() << " snapshot(s) and " << *output << "\n";
  });
});

}  // namespace
