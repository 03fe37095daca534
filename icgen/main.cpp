#include "sph/app/program.hpp"

int main(int argc, char** argv) {
  CLI::App app;
  sph::app::configure(app, "icgen", "icgen");
  return sph::app::run(app, argc, argv, [] {});
}
