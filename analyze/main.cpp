// analyze: subcommands live one per file (cmd_*.cpp) and register themselves.
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"

int main(int argc, char** argv) {
  CLI::App app;
  sph::app::configure(app, "analyze", "Analyse SPH snapshots: clumps, bound remnants, profiles, conservation, EOS tables, ParaView export");
  sph::app::add_subcommands("analyze", app);
  app.require_subcommand(1);
  // The chosen subcommand's callback does the work inside run(), so its errors follow the
  // one-line contract.
  return sph::app::run(app, argc, argv, [] {});
}
