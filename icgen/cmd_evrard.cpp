// icgen evrard: initial conditions of the Evrard (1988) collapse (sph/icgen/evrard.hpp),
// written as a SWIFT-layout HDF5 snapshot; run with [self_gravity] G = 1 and gamma 5/3.
#include <cstdio>
#include <memory>
#include <string>

#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/icgen/evrard.hpp"
#include "sph/io/snapshot.hpp"

namespace {

sph::app::Subcommand evrard_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "evrard",
      "Evrard (1988) collapse: rho = M/(2 pi R^2 r), u = 0.05, at rest (M = R = 1; "
      "run with G = 1, gamma 5/3); FCC lattice stretched r -> r^(3/2)");
  auto n = std::make_shared<std::size_t>(4000);
  auto u = std::make_shared<double>(0.05);
  auto eta = std::make_shared<double>(1.2348);
  auto out = std::make_shared<std::string>("-");
  cmd->add_option("--particles", *n, "approximate particle number (about 2.09 n^3)")
      ->check(sph::app::positive_number());
  cmd->add_option("--u", *u, "specific internal energy (G M / R units)");
  cmd->add_option("--eta", *eta, "h = eta (m/rho)^(1/3)");
  cmd->add_option("-o,--output", *out, "IC file, '-' = standard output");
  cmd->callback([=] {
    sph::icgen::EvrardSpec spec = sph::icgen::evrard_spec_for_particles(*n);
    spec.u = *u;
    spec.eta = *eta;
    const sph::io::Snapshot s = sph::icgen::make_evrard(spec);
    sph::io::write_snapshot(*out, s);
    std::fprintf(stderr, "icgen: evrard: %zu particles, FCC %zu cells across\n", s.particles.size(),
                 spec.n_side);
  });
});

}  // namespace
