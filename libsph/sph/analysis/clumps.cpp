#include "sph/analysis/clumps.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace sph::analysis {

namespace {

// Friends-of-friends over the linkable particles only; the others are their own group. Labels
// stay the smallest member's index: the linkable subset keeps the particles' order.
std::vector<std::uint32_t> linked_labels(const Particles& particles, const LinkRule& rule,
                                         std::span<const std::uint8_t> linkable) {
  std::span<const double> h;
  if (particles.has(Field::smoothing_length)) h = particles.real(Field::smoothing_length);
  const auto x = particles.vec(Field::position);
  if (linkable.empty()) return friends_of_friends(x, h, rule);
  const std::size_t n = particles.size();
  if (linkable.size() != n)
    throw std::invalid_argument("find_clumps: one linkable flag per particle");
  std::vector<std::uint32_t> subset;
  for (std::size_t i = 0; i < n; ++i)
    if (linkable[i]) subset.push_back(static_cast<std::uint32_t>(i));
  std::vector<double> sx(subset.size()), sy(subset.size()), sz(subset.size()), sh;
  for (std::size_t k = 0; k < subset.size(); ++k) {
    sx[k] = x.x[subset[k]];
    sy[k] = x.y[subset[k]];
    sz[k] = x.z[subset[k]];
    if (!h.empty()) sh.push_back(h[subset[k]]);
  }
  const std::vector<std::uint32_t> sub = friends_of_friends({sx, sy, sz}, sh, rule);
  std::vector<std::uint32_t> label(n);
  std::iota(label.begin(), label.end(), std::uint32_t{0});
  for (std::size_t k = 0; k < subset.size(); ++k) label[subset[k]] = subset[sub[k]];
  return label;
}

}  // namespace

ClumpCatalogue find_clumps(const Particles& particles, const LinkRule& rule,
                           std::size_t min_particles, std::span<const std::uint8_t> linkable) {
  const std::size_t n = particles.size();
  const std::vector<std::uint32_t> label = linked_labels(particles, rule, linkable);

  // Gather members per label (label = smallest index in the group).
  std::vector<std::uint32_t> count(n, 0);
  for (std::uint32_t l : label) ++count[l];
  std::vector<std::uint32_t> slot(n, UINT32_MAX);
  std::vector<std::vector<std::uint32_t>> groups;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t l = label[i];
    if (count[l] < min_particles) continue;
    if (slot[l] == UINT32_MAX) {
      slot[l] = static_cast<std::uint32_t>(groups.size());
      groups.emplace_back();
      groups.back().reserve(count[l]);
    }
    groups[slot[l]].push_back(static_cast<std::uint32_t>(i));
  }

  ClumpCatalogue cat;
  cat.table.kind = "clumps";
  cat.table.materials = materials_present(particles);
  const auto m = particles.real(Field::mass);
  for (std::size_t i = 0; i < n; ++i) cat.table.total_mass += m[i];

  std::vector<GroupSummary> summary(groups.size());
  std::vector<std::int64_t> tiebreak(groups.size());
  const bool ids = particles.has(Field::particle_id);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t g = 0; g < groups.size(); ++g) {
    summary[g] = summarise_group(particles, groups[g]);
    std::int64_t best = INT64_MAX;
    for (std::uint32_t i : groups[g])
      best = std::min(
          best, ids ? particles.integer(Field::particle_id)[i] : static_cast<std::int64_t>(i));
    tiebreak[g] = best;
  }
  std::vector<std::size_t> order(groups.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::make_tuple(-summary[a].mass, -static_cast<double>(summary[a].n_particles),
                           tiebreak[a]) <
           std::make_tuple(-summary[b].mass, -static_cast<double>(summary[b].n_particles),
                           tiebreak[b]);
  });

  cat.clump_id.assign(n, 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    GroupSummary s = summary[order[k]];
    s.id = static_cast<std::int64_t>(k + 1);
    s.mass_fraction = cat.table.total_mass > 0 ? s.mass / cat.table.total_mass : 0.0;
    for (std::uint32_t i : groups[order[k]]) cat.clump_id[i] = s.id;
    cat.table.groups.push_back(std::move(s));
    cat.members.push_back(std::move(groups[order[k]]));
  }
  for (std::size_t i = 0; i < n; ++i)
    if (cat.clump_id[i] == 0) cat.table.unbound_mass += m[i];
  return cat;
}

}  // namespace sph::analysis
