#include "sph/parallel/decomposition_report.hpp"

#include <algorithm>
#include <memory>
#include <numeric>
#include <sstream>
#include <utility>

#include "sph/core/format.hpp"
#include "sph/core/sfc.hpp"
#include "sph/gravity/moments.hpp"
#include "sph/gravity/tree_walk.hpp"
#include "sph/parallel/essential_size.hpp"
#include "sph/parallel/halos.hpp"
#include "sph/parallel/migration.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::parallel {

std::vector<std::int64_t> neighbour_costs(const Particles& p, std::span<const double> support) {
  // The search keeps spans of what it is given: positions sorted along the curve for speed,
  // the counts put back in the caller's order.
  const auto x = p.vec(Field::position);
  const auto order = morton_order(x);
  std::vector<double> sx(order.size()), sy(order.size()), sz(order.size()), H(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sx[i] = x.x[order[i]];
    sy[i] = x.y[order[i]];
    sz[i] = x.z[order[i]];
    H[i] = support[order[i]];
  }
  tree::NeighbourSearch search;
  search.build(ConstVec3Span{sx, sy, sz}, H, 1.0);
  std::vector<std::int64_t> sorted(order.size());
  search.for_each_group(tree::NeighbourMode::gather, [&](std::uint32_t first, std::uint32_t last,
                                                         std::span<const std::uint32_t> cand) {
    for (std::uint32_t i = first; i < last; ++i) {
      std::int64_t n = 0;
      for (std::uint32_t j : cand) {
        const double dx = sx[i] - sx[j], dy = sy[i] - sy[j], dz = sz[i] - sz[j];
        n += dx * dx + dy * dy + dz * dz < H[i] * H[i] ? 1 : 0;
      }
      sorted[i] = n;
    }
  });
  std::vector<std::int64_t> counts(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) counts[order[i]] = sorted[i];
  return counts;
}

DecompositionReport decomposition_report(const Particles& p, std::span<const double> support,
                                         std::span<const std::int64_t> cost,
                                         std::span<const int> ranks,
                                         const DecompositionOptions& options) {
  const Communicator one;
  const auto x = p.vec(Field::position);
  std::vector<std::uint64_t> keys = morton_keys(x, bounding_box(x));
  // Sorted by (key, ID) as the ranks hold them; support and cost follow the same permutation.
  const auto order = key_and_id_order(keys, p.integer(Field::particle_id));
  std::vector<std::uint64_t> sorted_keys(keys.size());
  std::vector<double> sx(keys.size()), sy(keys.size()), sz(keys.size()), H(keys.size());
  std::vector<std::int64_t> c(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted_keys[i] = keys[order[i]];
    sx[i] = x.x[order[i]];
    sy[i] = x.y[order[i]];
    sz[i] = x.z[order[i]];
    H[i] = support[order[i]];
    c[i] = cost[order[i]];
  }
  const KeyTree tree = build_key_tree(sorted_keys, options.bucket_size, one);
  const auto leaf_cost = leaf_sums(tree, sorted_keys, c, one);
  const auto extents = leaf_extents(tree, sorted_keys, ConstVec3Span{sx, sy, sz}, H, one);
  const double bytes_per_particle =
      static_cast<double>(p.bytes_per_particle() + sizeof(std::uint64_t)) +
      static_cast<double>(p.pool_bytes()) / static_cast<double>(std::max<std::size_t>(1, p.size()));

  // The serial tree code's tree, moments and split sink groups, for the essential trees.
  std::vector<double> sm, sh;
  std::unique_ptr<gravity::TreeWalk> walk;
  tree::Octree gtree;
  gravity::Moments moments;
  std::vector<tree::Node> groups;
  if (options.gravity && p.size() > 0) {
    const auto m = p.real(Field::mass);
    const auto h = p.real(Field::smoothing_length);
    for (const std::size_t i : order) {
      sm.push_back(m[i]);
      sh.push_back(h[i]);
    }
    const ConstVec3Span sorted{sx, sy, sz};
    walk = std::make_unique<gravity::TreeWalk>(sorted, sm, sh, options.gravity_config);
    gtree.build(sorted, sorted_keys, walk->reach(), 1.0, options.gravity_config.leaf_size);
    moments = gravity::node_moments(gtree, sorted, sm);
    groups = walk->split_groups(tree::group_nodes(gtree, options.gravity_config.group_size));
  }

  DecompositionReport report;
  report.particles = p.size();
  report.leaves = tree.leaf_count();
  for (int P : ranks) {
    const Domains d = split_by_cost(tree, leaf_cost, P, options.particle_cap);
    const Balance b = measure_balance(d, sorted_keys, c, one);
    const HaloCounts h = halo_counts(tree, extents, d, options.reach, options.period);
    DecompositionRow row;
    row.ranks = P;
    row.particles_max = *std::max_element(b.particles.begin(), b.particles.end());
    row.particle_ratio = b.particle_ratio();
    row.cost_ratio = b.cost_ratio();
    const std::int64_t halo_total =
        std::accumulate(h.particles.begin(), h.particles.end(), std::int64_t{0});
    row.halo_mean = static_cast<double>(halo_total) / P;
    row.halo_max = *std::max_element(h.particles.begin(), h.particles.end());
    row.halo_leaves_max = *std::max_element(h.leaves.begin(), h.leaves.end());
    row.halo_bytes_max = static_cast<double>(row.halo_max) * bytes_per_particle;
    if (walk) {
      std::vector<std::int64_t> offsets{0};
      for (const std::int64_t k : b.particles) offsets.push_back(offsets.back() + k);
      for (const EssentialSize& e :
           essential_sizes(*walk, gravity::WalkTree{gtree.nodes(), &moments}, groups,
                           options.gravity_config, false, offsets)) {
        row.let_nodes_max = std::max(row.let_nodes_max, static_cast<std::int64_t>(e.nodes));
        row.let_particles_max =
            std::max(row.let_particles_max, static_cast<std::int64_t>(e.particles));
      }
    }
    report.rows.push_back(row);
  }
  return report;
}

namespace {
const char* const columns[] = {
    "ranks",         "particles_max",    "particles_max_over_mean", "cost_max_over_mean",
    "halo_mean",     "halo_max",         "halo_leaves_max",         "halo_mb_max",
    "let_nodes_max", "let_particles_max"};

std::vector<std::string> cells(const DecompositionRow& r) {
  return {std::to_string(r.ranks),
          std::to_string(r.particles_max),
          format_number(r.particle_ratio, 4),
          format_number(r.cost_ratio, 4),
          format_number(r.halo_mean, 6),
          std::to_string(r.halo_max),
          std::to_string(r.halo_leaves_max),
          format_number(r.halo_bytes_max / 1e6, 4),
          std::to_string(r.let_nodes_max),
          std::to_string(r.let_particles_max)};
}
}  // namespace

std::string format_tsv(const DecompositionReport& report) {
  std::ostringstream out;
  out << "# " << report.particles << " particles, " << report.leaves << " leaves of the key tree\n";
  for (std::size_t k = 0; k < std::size(columns); ++k) out << (k ? "\t" : "") << columns[k];
  out << "\n";
  for (const auto& row : report.rows) {
    const auto c = cells(row);
    for (std::size_t k = 0; k < c.size(); ++k) out << (k ? "\t" : "") << c[k];
    out << "\n";
  }
  return out.str();
}

std::string format_json(const DecompositionReport& report) {
  std::ostringstream out;
  out << "{\"particles\": " << report.particles << ", \"leaves\": " << report.leaves
      << ", \"rows\": [";
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    const auto c = cells(report.rows[i]);
    out << (i ? ", " : "") << "{";
    for (std::size_t k = 0; k < c.size(); ++k)
      out << (k ? ", " : "") << "\"" << columns[k] << "\": " << c[k];
    out << "}";
  }
  out << "]}\n";
  return out.str();
}

}  // namespace sph::parallel
