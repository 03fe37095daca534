#pragma once
// The decomposition of one snapshot for P virtual ranks in one process (`analyze
// decomposition`): the same key tree, split and halo search a run on P ranks makes (the
// functions of domains.hpp and halos.hpp with the one-process communicator), so a real run's
// balance and halos can be read off before it is started, for rank counts this machine
// cannot run.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/gravity/gravity.hpp"

namespace sph::parallel {

struct DecompositionOptions {
  std::int64_t bucket_size = 64;   ///< most particles per leaf of the key tree
  double reach = 1.1;              ///< halo reach in units of H (the density loop's margin)
  double particle_cap = 1.5;       ///< most particles per rank over the mean
  std::array<double, 3> period{};  ///< periodic box sides (0: open axis)
  /// Count each rank's locally essential tree of self-gravity (the tree code with this
  /// configuration, without old accelerations or grad-h terms); needs masses and h.
  bool gravity = true;
  gravity::GravityConfig gravity_config;
};

/// One rank count's figures: max/mean of particles and cost over the ranks, halo particles
/// received per rank (mean, max), the bytes of the largest rank's halo exchange (every
/// allocated field of the particles, as pack() sends them, and the key), and the most tree
/// nodes and particles (its own among them) one rank's gravity walk holds
/// (essential_size.hpp).
struct DecompositionRow {
  int ranks = 1;
  std::int64_t particles_max = 0;
  double particle_ratio = 0, cost_ratio = 0;
  double halo_mean = 0;
  std::int64_t halo_max = 0, halo_leaves_max = 0;
  double halo_bytes_max = 0;
  std::int64_t let_nodes_max = 0, let_particles_max = 0;
};

struct DecompositionReport {
  std::size_t particles = 0, leaves = 0;
  std::vector<DecompositionRow> rows;
};

/// Each particle's neighbours within its support radius (itself included): the modelled
/// cost of its pair loops, as a run would measure it. Positions of `p` in any order.
std::vector<std::int64_t> neighbour_costs(const Particles& p, std::span<const double> support);

/// The report of `p` (positions; support radii `support`, one per particle; `cost` per
/// particle, e.g. its neighbour count) for each rank count in `ranks`.
DecompositionReport decomposition_report(const Particles& p, std::span<const double> support,
                                         std::span<const std::int64_t> cost,
                                         std::span<const int> ranks,
                                         const DecompositionOptions& options = {});

/// The report as a TSV table with a header line (`format_tsv`) or JSON.
std::string format_tsv(const DecompositionReport& report);
std::string format_json(const DecompositionReport& report);

}  // namespace sph::parallel
