// icgen: subcommands live one per file (cmd_*.cpp) and register themselves.
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"

int main(int argc, char** argv) {
  CLI::App app;
  sph::app::configure(app, "icgen", "Build bodies for SPH impact simulations: hydrostatic profiles, particles, relaxation, impact set-ups");
  sph::app::add_subcommands("icgen", app);
  app.require_subcommand(1);
  // The chosen subcommand's callback does the work inside run(), so its errors follow the
  // one-line contract.
  return sph::app::run(app, argc, argv, [] {});
}
