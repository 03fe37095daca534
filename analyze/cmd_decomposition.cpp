// analyze decomposition SNAP --ranks 2,4,...,1024 [--bucket 64] [--cost neighbours|count]
//                            [--kernel K] [--opening-angle 0.5] [--format tsv|json]
// The domain decomposition of a snapshot for P virtual ranks in one process
// (sph/parallel/decomposition_report.hpp): balance of particles and cost, halo particles per
// rank and the bytes of the largest halo exchange, and the largest locally essential tree of
// the tree code's gravity (nodes, particles), as a run on P ranks would find them.
#include <memory>
#include <string>
#include <vector>

#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/parallel/decomposition_report.hpp"

namespace {

struct Options {
  std::string input, format = "tsv", cost = "neighbours", kernel;
  std::vector<int> ranks{2, 4, 8, 16, 32, 64};
  std::int64_t bucket = 64;
  double reach = 1.1, opening_angle = 0.5;
};

sph::app::Subcommand decomposition_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "decomposition",
      "the domain decomposition for P virtual ranks: particles and cost per rank (max/mean), "
      "halo particles per rank, bytes of the largest halo exchange, the largest locally "
      "essential tree of the tree code's gravity");
  auto o = std::make_shared<Options>();
  cmd->add_option("snapshot", o->input, "snapshot (.h5/.hdf5), '-' = standard input")->required();
  cmd->add_option("--ranks", o->ranks, "rank counts, comma separated")
      ->delimiter(',')
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->add_option("--bucket", o->bucket, "most particles per leaf of the global key tree")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->add_option("--reach", o->reach, "halo reach in units of the support radius H (>= 1)")
      ->check(CLI::Range(1.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--cost", o->cost,
                  "cost per particle: its neighbours within H (neighbours) or 1 (count)")
      ->check(CLI::IsMember({"neighbours", "count"}))
      ->capture_default_str();
  cmd->add_option("--kernel", o->kernel,
                  "kernel for H = gamma_K h (default: the run's hydro:kernel, else wendland_c2)");
  cmd->add_option("--opening-angle", o->opening_angle,
                  "the tree code's opening angle for the essential trees (kernel softening, "
                  "the geometric criterion)")
      ->check(CLI::Range(0.05, 2.0))
      ->capture_default_str();
  cmd->add_option("--format", o->format, "tsv or json")
      ->check(CLI::IsMember({"tsv", "json"}))
      ->capture_default_str();
  cmd->callback([o] {
    sph::io::ReadOptions read;
    read.required = {sph::Field::position, sph::Field::smoothing_length, sph::Field::mass,
                     sph::Field::particle_id};
    const sph::io::Snapshot snap = sph::io::read_snapshot(o->input, read);
    const auto type =
        o->kernel.empty() ? sph::io::run_kernel(snap) : sph::kernels::parse_kernel_type(o->kernel);
    const double gamma = sph::kernels::kernel_gamma(type, 3);
    std::vector<double> support;
    for (const double h : snap.particles.real(sph::Field::smoothing_length))
      support.push_back(gamma * h);
    const auto cost = o->cost == "count" ? std::vector<std::int64_t>(snap.particles.size(), 1)
                                         : sph::parallel::neighbour_costs(snap.particles, support);
    sph::parallel::DecompositionOptions options;
    options.bucket_size = o->bucket;
    options.reach = o->reach;
    options.gravity_config.theta = o->opening_angle;
    options.gravity_config.softening = type == sph::kernels::KernelType::cubic_spline
                                           ? sph::gravity::SofteningKind::cubic_spline
                                           : sph::gravity::SofteningKind::wendland_c2;
    if (snap.header.periodic)
      for (int c = 0; c < 3; ++c) options.period[c] = snap.header.box_size[c];
    const auto report =
        sph::parallel::decomposition_report(snap.particles, support, cost, o->ranks, options);
    sph::io::write_standard_output(o->format == "json" ? sph::parallel::format_json(report)
                                                       : sph::parallel::format_tsv(report));
  });
});

}  // namespace
