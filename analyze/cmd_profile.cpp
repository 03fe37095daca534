// analyze profile SNAP [--bins 100] [--center com|potential]: radial profile CSV
// (sph/analysis/radial_profile.hpp), columns as icgen profile's.
#include <memory>
#include <optional>
#include <string>

#include "sph/analysis/radial_profile.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"

namespace {

struct Options {
  std::string input, centre = "com", output = "-";
  sph::analysis::ProfileOptions p;
};

sph::app::Subcommand profile_command("analyze", [](CLI::App& parent) {
  auto* cmd =
      parent.add_subcommand("profile",
                            "radial profile (r,m_enc,rho,P,T,u,material_id,frac_<id>) as CSV, like "
                            "icgen profile's");
  auto o = std::make_shared<Options>();
  cmd->add_option("snapshot", o->input, "snapshot (.h5/.hdf5), '-' = standard input")->required();
  cmd->add_option("--bins", o->p.bins, "number of shells, linear in r")->capture_default_str();
  cmd->add_option("--center", o->centre,
                  "com (centre of mass) or potential (the particle of deepest Potentials)")
      ->check(CLI::IsMember({"com", "potential"}))
      ->capture_default_str();
  cmd->add_option("--r-max", o->p.r_max, "outer radius (default: encloses 99% of the mass)");
  cmd->add_option("-o,--output", o->output, "CSV file, '-' = standard output")
      ->capture_default_str();
  cmd->callback([o] {
    sph::io::ReadOptions read;
    read.required = {sph::Field::position, sph::Field::mass};
    if (o->centre == "potential") read.required.push_back(sph::Field::potential);
    const auto snap = sph::io::read_snapshot(o->input, read);
    o->p.centre = o->centre == "potential" ? sph::analysis::ProfileCentre::potential
                                           : sph::analysis::ProfileCentre::com;
    const std::string csv = sph::analysis::radial_profile_csv(snap.particles, o->p, o->input);
    if (sph::io::is_stream(o->output))
      sph::io::write_standard_output(csv);
    else
      sph::io::write_file_atomically(o->output, csv);
  });
});

}  // namespace
