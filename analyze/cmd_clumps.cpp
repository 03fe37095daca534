// analyze clumps SNAP [--link 1.0] [--absolute-link L] [--max-damage D] [--format tsv|json]
//                [--write-ids out.h5]
// Friends-of-friends clumps (sph/analysis/clumps.hpp, pair rule in fof.hpp).
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sph/analysis/clumps.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"
#include "write_ids.hpp"

namespace {

struct Options {
  std::string input, format = "tsv", write_ids;
  double link = 1.0;
  std::optional<double> absolute, max_damage;
  std::size_t min_particles = 2;
};

sph::app::Subcommand clumps_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "clumps",
      "friends-of-friends clumps: i, j linked if |r_ij| < b (h_i + h_j)/2 (b = --link, "
      "default 1.0) or |r_ij| < --absolute-link; table largest first");
  auto o = std::make_shared<Options>();
  cmd->add_option("snapshot", o->input, "snapshot (.h5/.hdf5), '-' = standard input")->required();
  cmd->add_option("--link", o->link, "linking factor b in units of (h_i + h_j)/2")
      ->capture_default_str();
  cmd->add_option("--absolute-link", o->absolute, "linking length in metres (overrides --link)");
  cmd->add_option("--min-particles", o->min_particles,
                  "smallest clump listed; smaller ones count as unbound mass")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->add_option("--max-damage", o->max_damage,
                  "fragments of a broken solid: only particles with Damages <= D link (D < 1: "
                  "fully damaged rubble is no fragment's glue)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--format", o->format, "tsv or json")
      ->check(CLI::IsMember({"tsv", "json"}))
      ->capture_default_str();
  cmd->add_option("--write-ids", o->write_ids,
                  "write the snapshot with ClumpIDs (1 = largest, 0 = none) to this file")
      ->check(sph::app::not_standard_output());
  cmd->callback([o] {
    sph::io::ReadOptions read;
    read.required = {sph::Field::position, sph::Field::mass};
    if (!o->absolute) read.required.push_back(sph::Field::smoothing_length);
    if (o->max_damage) read.required.push_back(sph::Field::damage);
    sph::io::Snapshot snap = sph::io::read_snapshot(o->input, read);
    sph::analysis::LinkRule rule;
    rule.b = o->link;
    rule.absolute = o->absolute;
    std::vector<std::uint8_t> linkable;
    if (o->max_damage)
      for (const double D : std::as_const(snap.particles).real(sph::Field::damage))
        linkable.push_back(D <= *o->max_damage ? 1 : 0);
    const auto cat = sph::analysis::find_clumps(snap.particles, rule, o->min_particles, linkable);
    if (!o->write_ids.empty())
      analyze_cli::write_with_ids(o->write_ids, snap, sph::Field::clump_id, cat.clump_id);
    sph::io::write_standard_output(o->format == "json" ? sph::analysis::format_json(cat.table)
                                                       : sph::analysis::format_tsv(cat.table));
  });
});

}  // namespace
