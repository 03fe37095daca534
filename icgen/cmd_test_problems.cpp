// icgen sod | sedov | noh | cloud: initial conditions of the hydrodynamics verification problems
// (sph/icgen/test_problems.hpp for the set-ups), written as SWIFT-layout HDF5 snapshots.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/core/error.hpp"
#include "sph/icgen/test_problems.hpp"
#include "sph/io/snapshot.hpp"

namespace {

void report(const char* name, const sph::io::Snapshot& s, const std::string& detail) {
  std::fprintf(stderr, "icgen: %s: %zu particles, %s\n", name, s.particles.size(), detail.c_str());
}

sph::app::Subcommand sod_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "sod",
      "Sod (1978) shock tube: periodic box of length 2, rho 1 / P 1 on [0,1), rho 0.125 / "
      "P 0.1 on [1,2); 1D uniform spacing or 3D FCC lattices (2 x 0.5 x 0.5, 8:1 by number)");
  auto dim = std::make_shared<int>(1);
  auto n = std::make_shared<std::size_t>(450);
  auto gamma = std::make_shared<double>(1.4);
  auto eta = std::make_shared<double>(1.2348);
  auto out = std::make_shared<std::string>("-");
  cmd->add_option("--dimension", *dim, "1 or 3")->check(CLI::IsMember({1, 3}));
  cmd->add_option("--particles", *n,
                  "total particle number (rounded: 1D 9/8 of a multiple of "
                  "8; 3D 9 n^3 with n even)")
      ->check(sph::app::positive_number());
  cmd->add_option("--gamma", *gamma, "adiabatic index for u = P/((gamma-1) rho)");
  cmd->add_option("--eta", *eta, "h = eta (m/rho)^(1/d)");
  cmd->add_option("-o,--output", *out, "IC file, '-' = standard output");
  cmd->callback([=] {
    sph::icgen::SodSpec spec = sph::icgen::sod_spec_for_particles(*dim, *n);
    spec.gamma = *gamma;
    spec.eta = *eta;
    const sph::io::Snapshot s = sph::icgen::make_sod(spec);
    sph::io::write_snapshot(*out, s);
    report("sod", s, std::to_string(*dim) + "D, gamma " + std::to_string(*gamma));
  });
});

sph::app::Subcommand sedov_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "sedov",
      "Sedov-Taylor blast: lattice in the periodic unit box, E in the central particles "
      "(cubic-spline-weighted), cold background");
  auto n = std::make_shared<std::size_t>(4096);
  auto lattice = std::make_shared<std::string>("cubic");
  auto energy = std::make_shared<double>(1.0);
  auto contrast = std::make_shared<double>(1e7);
  auto eta = std::make_shared<double>(1.2348);
  auto out = std::make_shared<std::string>("-");
  cmd->add_option("--particles", *n,
                  "total particle number (rounded to n^3, or 4 n^3 for fcc, n even)")
      ->check(sph::app::positive_number());
  cmd->add_option("--lattice", *lattice, "cubic or fcc")->check(CLI::IsMember({"cubic", "fcc"}));
  cmd->add_option("--energy", *energy, "blast energy E");
  cmd->add_option("--contrast", *contrast, "max(u) / background u")->check(CLI::Range(1.0, 1e300));
  cmd->add_option("--eta", *eta, "h = eta (m/rho)^(1/3)");
  cmd->add_option("-o,--output", *out, "IC file, '-' = standard output");
  cmd->callback([=] {
    sph::icgen::SedovSpec spec =
        sph::icgen::sedov_spec_for_particles(*n, sph::icgen::parse_lattice(*lattice));
    spec.energy = *energy;
    spec.energy_contrast = *contrast;
    spec.eta = *eta;
    const sph::io::Snapshot s = sph::icgen::make_sedov(spec);
    sph::io::write_snapshot(*out, s);
    report("sedov", s, *lattice + " lattice " + std::to_string(spec.n_side) + "^3");
  });
});

sph::app::Subcommand noh_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "noh",
      "Noh (1987) implosion: uniform sphere of radius 1 at the origin, v = -r_hat, P0 = 1e-6");
  auto n = std::make_shared<std::size_t>(17000);
  auto lattice = std::make_shared<std::string>("fcc");
  auto gamma = std::make_shared<double>(5.0 / 3.0);
  auto p0 = std::make_shared<double>(1e-6);
  auto eta = std::make_shared<double>(1.2348);
  auto out = std::make_shared<std::string>("-");
  cmd->add_option("--particles", *n, "approximate particle number in the sphere")
      ->check(sph::app::positive_number());
  cmd->add_option("--lattice", *lattice, "cubic or fcc")->check(CLI::IsMember({"cubic", "fcc"}));
  cmd->add_option("--gamma", *gamma, "adiabatic index for u = P0/((gamma-1) rho0)");
  cmd->add_option("--pressure", *p0, "initial pressure P0");
  cmd->add_option("--eta", *eta, "h = eta (m/rho)^(1/3)");
  cmd->add_option("-o,--output", *out, "IC file, '-' = standard output");
  cmd->callback([=] {
    sph::icgen::NohSpec spec =
        sph::icgen::noh_spec_for_particles(*n, sph::icgen::parse_lattice(*lattice));
    spec.gamma = *gamma;
    spec.p0 = *p0;
    spec.eta = *eta;
    const sph::io::Snapshot s = sph::icgen::make_noh(spec);
    sph::io::write_snapshot(*out, s);
    report("noh", s, *lattice + " lattice, " + std::to_string(spec.n_side) + " cells across");
  });
});

sph::app::Subcommand cloud_command("icgen", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "cloud", "random cloud in the unit sphere: random masses, velocities and internal energies");
  auto spec = std::make_shared<sph::icgen::RandomCloudSpec>();
  auto out = std::make_shared<std::string>("-");
  cmd->add_option("--particles", spec->particles, "particle number")
      ->check(sph::app::positive_number());
  cmd->add_option("--seed", spec->seed, "random seed");
  cmd->add_option("-o,--output", *out, "IC file, '-' = standard output");
  cmd->callback([=] {
    const sph::io::Snapshot s = sph::icgen::make_random_cloud(*spec);
    sph::io::write_snapshot(*out, s);
    report("cloud", s, "seed " + std::to_string(spec->seed));
  });
});

}  // namespace
