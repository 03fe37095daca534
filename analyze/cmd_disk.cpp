// analyze disk SNAP [--format tsv|json]: planet, disk and escaping matter by Keplerian orbits
// about the largest remnant (sph/analysis/disk.hpp).
#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sph/analysis/disk.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"
#include "write_ids.hpp"

namespace {

struct Options {
  std::string input, format = "tsv", write_ids;
  sph::analysis::DiskOptions d;
};

sph::app::Subcommand disk_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "disk",
      "planet, disk and escaping matter about the largest remnant: a particle whose Keplerian "
      "periapsis lies within the planet's radius belongs to the planet, a bound one beyond it "
      "to the disk (Canup 2004); with the Roche radius and the satellite mass predicted by "
      "Ida et al. (1997)");
  auto o = std::make_shared<Options>();
  cmd->add_option("snapshot", o->input, "snapshot (.h5/.hdf5), '-' = standard input")->required();
  cmd->add_option("--format", o->format, "tsv or json")
      ->check(CLI::IsMember({"tsv", "json"}))
      ->capture_default_str();
  cmd->add_option("--G", o->d.remnant.G,
                  "gravitational constant (SI default 6.67430e-11, CODATA 2018)")
      ->capture_default_str();
  cmd->add_option("--link", o->d.remnant.link.b, "FoF linking factor for the seed remnant")
      ->capture_default_str();
  cmd->add_option("--satellite-density", o->d.satellite_density,
                  "satellite bulk density for the Roche radius, kg/m^3 (default: the Moon's)")
      ->capture_default_str();
  cmd->add_option("--dense-fraction", o->d.dense_fraction,
                  "the planet's body (its centre and radius) counts particles denser than this "
                  "fraction of the seed remnant's median density")
      ->capture_default_str();
  cmd->add_option("--max-iterations", o->d.max_iterations, "of the planet's membership")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->add_option("--write-ids", o->write_ids,
                  "write the snapshot with DiskComponents (0 planet, 1 disk, 2 escaping) to this "
                  "file, e.g. to colour them in ParaView after analyze vtk")
      ->check(sph::app::not_standard_output());
  cmd->callback([o] {
    sph::io::ReadOptions read;
    read.required = {sph::Field::position, sph::Field::velocity, sph::Field::mass,
                     sph::Field::smoothing_length, sph::Field::density};
    sph::io::Snapshot snap = sph::io::read_snapshot(o->input, read);
    const auto res = sph::analysis::find_disk(snap.particles, o->d);
    if (!res.converged)
      sph::app::warn("analyze", o->input + ": the planet's membership did not converge in " +
                                    std::to_string(o->d.max_iterations) +
                                    " iterations; the last one is reported");
    if (!o->write_ids.empty()) {
      std::vector<std::int64_t> ids(res.component.size());
      std::transform(res.component.begin(), res.component.end(), ids.begin(),
                     [](auto c) { return static_cast<std::int64_t>(c); });
      analyze_cli::write_with_ids(o->write_ids, snap, sph::Field::disk_component, ids);
    }
    const auto materials = sph::analysis::materials_present(snap.particles);
    if (o->format == "tsv")
      std::cerr << "analyze: disk: planet_radius " << res.planet_radius
                << " m mass_within_planet_radius " << res.mass_within_planet_radius
                << " kg roche_radius " << res.roche_radius << " m disk_mass_beyond_roche "
                << res.disk_mass_beyond_roche << " kg predicted_satellite_mass "
                << res.predicted_satellite_mass << " kg iterations " << res.iterations << '\n';
    sph::io::write_standard_output(o->format == "json"
                                       ? sph::analysis::format_disk_json(res, materials)
                                       : sph::analysis::format_disk_tsv(res, materials));
  });
});

}  // namespace
