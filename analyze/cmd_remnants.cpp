// analyze remnants SNAP [--format tsv|json] [--surface FILE.vtp]: bound-mass iteration
// (sph/analysis/remnants.hpp), then each remnant's shape (sph/analysis/remnant_shape.hpp).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sph/analysis/remnant_shape.hpp"
#include "sph/analysis/remnants.hpp"
#include "sph/analysis/shape_surface_vtp.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"
#include "write_ids.hpp"

namespace {

struct Options {
  std::string input, format = "tsv", criterion = "energy", potential = "auto", write_ids, surface;
  sph::analysis::RemnantOptions r;
  sph::analysis::ShapeOptions shape;
  bool no_merge = false;
};

sph::app::Subcommand remnants_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "remnants",
      "bound remnants: seed with the largest FoF clump, keep particles with negative energy "
      "relative to the remnant, repeat until the membership does not change; then the next");
  auto o = std::make_shared<Options>();
  cmd->add_option("snapshot", o->input, "snapshot (.h5/.hdf5), '-' = standard input")->required();
  cmd->add_option("--format", o->format, "tsv or json")
      ->check(CLI::IsMember({"tsv", "json"}))
      ->capture_default_str();
  cmd->add_option("--G", o->r.G, "gravitational constant (SI default 6.67430e-11, CODATA 2018)")
      ->capture_default_str();
  cmd->add_option("--link", o->r.link.b, "FoF linking factor for the seed clumps")
      ->capture_default_str();
  cmd->add_option("--criterion", o->criterion,
                  "energy (kinetic in the remnant frame + members' potential < 0) or miluphcuda "
                  "(speed below the two-body escape speed)")
      ->check(CLI::IsMember({"energy", "miluphcuda"}))
      ->capture_default_str();
  cmd->add_option("--potential", o->potential,
                  "members' potential: direct sum, tree (quadrupoles), monopole (spherical "
                  "average), or auto (direct up to --direct-limit particles, else tree)")
      ->check(CLI::IsMember({"auto", "direct", "tree", "monopole"}))
      ->capture_default_str();
  cmd->add_option("--direct-limit", o->r.direct_limit,
                  "auto: direct-sum potentials up to this many particles, else the tree")
      ->capture_default_str();
  cmd->add_option("--opening-angle", o->r.opening_angle, "tree opening angle theta")
      ->capture_default_str();
  cmd->add_option("--min-particles", o->r.min_particles, "smallest remnant")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->add_option("--max-remnants", o->r.max_remnants, "stop after this many remnants")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->add_option("--max-iterations", o->r.max_iterations, "per remnant")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->add_flag("--no-merge", o->no_merge,
                "keep a remnant that is bound to a larger one as a pair of point masses apart");
  cmd->add_option("--write-ids", o->write_ids,
                  "write the snapshot with RemnantIDs (1 = largest, 0 = none) to this file")
      ->check(sph::app::not_standard_output());
  cmd->add_option("--alpha-spacings", o->shape.alpha_spacings,
                  "alpha-shape radius in typical particle spacings (m/rho)^(1/3) for the "
                  "remnants' volume and surface")
      ->check(sph::app::positive_number())
      ->capture_default_str();
  cmd->add_option("--surface", o->surface,
                  "write every remnant's alpha-shape surface (triangles with a RemnantID cell "
                  "array) to this VTK PolyData file (.vtp)")
      ->check(sph::app::not_standard_output());
  cmd->callback([o] {
    sph::io::ReadOptions read;
    read.required = {sph::Field::position, sph::Field::velocity, sph::Field::mass,
                     sph::Field::smoothing_length};
    sph::io::Snapshot snap = sph::io::read_snapshot(o->input, read);
    o->r.merge_bound = !o->no_merge;
    using sph::analysis::PotentialMethod;
    if (o->potential == "direct") o->r.potential = PotentialMethod::direct;
    if (o->potential == "tree") o->r.potential = PotentialMethod::tree;
    if (o->potential == "monopole") o->r.potential = PotentialMethod::monopole;
    o->r.criterion = o->criterion == "miluphcuda" ? sph::analysis::BoundCriterion::miluphcuda
                                                  : sph::analysis::BoundCriterion::energy;
    auto res = sph::analysis::find_remnants(snap.particles, o->r);
    if (!res.converged)
      sph::app::warn("analyze", o->input + ": bound-mass iteration did not converge in " +
                                    std::to_string(o->r.max_iterations) +
                                    " iterations; the last membership is reported");
    std::vector<sph::analysis::ShapeSurface> surfaces;
    sph::analysis::add_remnant_shapes(snap.particles, res, o->shape,
                                      o->surface.empty() ? nullptr : &surfaces);
    if (!o->surface.empty()) {
      std::vector<std::int64_t> ids;
      for (const auto& g : res.table.groups) ids.push_back(g.id);
      sph::analysis::write_surface_vtp(o->surface, surfaces, ids);
    }
    if (!o->write_ids.empty())
      analyze_cli::write_with_ids(o->write_ids, snap, sph::Field::remnant_id, res.remnant_id);
    if (o->format == "tsv")
      std::cerr << "analyze: remnants: total_mass " << res.table.total_mass << " unbound_mass "
                << res.table.unbound_mass << " escaping_mass "
                << res.table.extra_totals.front().second << " kg\n";
    sph::io::write_standard_output(o->format == "json" ? sph::analysis::format_json(res.table)
                                                       : sph::analysis::format_tsv(res.table));
  });
});

}  // namespace
