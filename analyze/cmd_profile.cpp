// analyze profile SNAP [--bins 100] [--center com|potential]: radial profile CSV
// (sph/analysis/radial_profile.hpp), columns as icgen profile's.
#include <memory>
#include <optional>
#include <string>

#include "sph/analysis/radial_profile.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/numeric_table.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"
#include "sph/render/plot.hpp"

namespace {

/// Density, pressure (log) and temperature against radius in km: the snapshot's shells as
/// markers, the reference profile as a line.
sph::render::PlotSpec profile_plot(const sph::io::NumericTable& shells,
                                   const std::optional<sph::io::NumericTable>& reference,
                                   const std::string& name) {
  auto km = [](std::vector<double> r) {
    for (double& x : r) x /= 1000.0;
    return r;
  };
  sph::render::PlotSpec spec;
  spec.title = "Radial profile: " + name;
  spec.x_label = "radius (km)";
  const std::pair<const char*, const char*> quantities[] = {
      {"rho", "density (kg m^{-3})"}, {"P", "pressure (Pa)"}, {"T", "temperature (K)"}};
  for (const auto& [column, label] : quantities) {
    sph::render::Panel panel;
    panel.y_label = label;
    panel.log_y = std::string(column) == "P";
    auto markers = [&](const char* field, const std::string& legend, int colour) {
      sph::render::Series s;
      s.label = legend;
      s.x = km(shells.values("r"));
      s.y = shells.values(field);
      s.line = false;
      s.markers = true;
      s.colour = colour;
      panel.series.push_back(std::move(s));
    };
    const bool density = std::string(column) == "rho";
    if (density && shells.column("rho_sph")) {
      markers("rho_sph", "snapshot: SPH density, shell mean", 0);
      markers("rho", "snapshot: shell mass / volume", 2);
    } else {
      markers(column, "snapshot shells", 0);
    }
    if (reference) {
      sph::render::Series ref;
      ref.label = "reference profile";
      ref.x = km(reference->values("r"));
      ref.y = reference->values(column);
      ref.colour = 1;
      panel.series.push_back(std::move(ref));
    }
    spec.panels.push_back(std::move(panel));
  }
  return spec;
}

struct Options {
  std::string input, centre = "com", output = "-", plot, reference;
  sph::analysis::ProfileOptions p;
};

sph::app::Subcommand profile_command("analyze", [](CLI::App& parent) {
  auto* cmd =
      parent.add_subcommand("profile",
                            "radial profile (r,m_enc,rho,P,T,u,material_id,frac_<id>,rho_sph) as "
                            "CSV, like icgen profile's");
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
  cmd->add_option("--plot", o->plot,
                  "also draw density, pressure and temperature against radius (PNG)")
      ->check(sph::app::not_standard_output());
  cmd->add_option("--reference", o->reference,
                  "icgen profile CSV drawn as lines beside the snapshot's shells (with --plot)");
  cmd->callback([o] {
    if (!o->reference.empty() && o->plot.empty())
      throw sph::InputError("--reference", "is drawn only with --plot FILE.png");
    sph::io::ReadOptions read;
    read.required = {sph::Field::position, sph::Field::mass};
    if (o->centre == "potential") read.required.push_back(sph::Field::potential);
    const auto snap = sph::io::read_snapshot(o->input, read);
    o->p.centre = o->centre == "potential" ? sph::analysis::ProfileCentre::potential
                                           : sph::analysis::ProfileCentre::com;
    const std::string csv = sph::analysis::radial_profile_csv(snap.particles, o->p, o->input);
    if (!o->plot.empty()) {
      const auto shells = sph::io::parse_numeric_table(csv, ',', o->input);
      std::optional<sph::io::NumericTable> reference;
      if (!o->reference.empty()) reference = sph::io::read_numeric_table(o->reference, ',');
      sph::render::write_plot(profile_plot(shells, reference, o->input), o->plot);
    }
    if (sph::io::is_stream(o->output))
      sph::io::write_standard_output(csv);
    else
      sph::io::write_file_atomically(o->output, csv);
  });
});

}  // namespace
