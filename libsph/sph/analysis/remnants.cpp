#include "sph/analysis/remnants.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "sph/analysis/clumps.hpp"
#include "sph/analysis/shrinking_sphere.hpp"
#include "sph/core/error.hpp"

namespace sph::analysis {

namespace {

struct Moments {
  double M = 0;
  std::array<double, 3> R{0, 0, 0}, V{0, 0, 0};
};

Moments moments(const Particles& p, std::span<const std::uint32_t> members) {
  const auto m = p.real(Field::mass);
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  Moments mo;
  double sx[3] = {0, 0, 0}, sv[3] = {0, 0, 0};
  for (std::uint32_t i : members) {
    mo.M += m[i];
    for (int c = 0; c < 3; ++c) {
      sx[c] += m[i] * x[c][i];
      sv[c] += m[i] * v[c][i];
    }
  }
  if (mo.M > 0)
    for (std::size_t c = 0; c < 3; ++c) {
      mo.R[c] = sx[c] / mo.M;
      mo.V[c] = sv[c] / mo.M;
    }
  return mo;
}

/// Specific energy of each candidate relative to the remnant `members` (negative = bound).
void binding_energy(const Particles& p, std::span<const std::uint32_t> members,
                    std::span<const std::uint32_t> candidates, const Moments& mo,
                    const RemnantOptions& opt, BoundCriterion criterion, PotentialMethod method,
                    std::vector<double>& e) {
  const PotentialOptions po{method, opt.G, opt.opening_angle};
  const auto m = p.real(Field::mass);
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  e.resize(candidates.size());
  if (criterion == BoundCriterion::energy) {
    remnant_potential(x, m, members, candidates, mo.R, po, e);
  } else {
    // miluphcuda: the two-body escape speed, phi = -G (M_-i + m_i) / r.
    const auto nc = static_cast<std::int64_t>(candidates.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < nc; ++k) {
      const std::uint32_t i = candidates[static_cast<std::size_t>(k)];
      const bool member = std::binary_search(members.begin(), members.end(), i);
      const double Mi = (member ? mo.M - m[i] : mo.M) + m[i];
      const double dx = x.x[i] - mo.R[0], dy = x.y[i] - mo.R[1], dz = x.z[i] - mo.R[2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      e[static_cast<std::size_t>(k)] = r > 0 ? -opt.G * Mi / r : -HUGE_VAL;
    }
  }
  const auto nc = static_cast<std::int64_t>(candidates.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < nc; ++k) {
    const std::uint32_t i = candidates[static_cast<std::size_t>(k)];
    const double dv[3] = {v.x[i] - mo.V[0], v.y[i] - mo.V[1], v.z[i] - mo.V[2]};
    e[static_cast<std::size_t>(k)] += 0.5 * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
  }
}

// Step 1's seed: the clump's remaining members within the radius that holds a quarter of
// their mass about their densest concentration (shrinking_sphere.hpp). That sphere lies within
// one body if the largest holds a quarter of the clump (a half-mass sphere about the lighter of
// two near-equal bodies reaches into the other), and is heavy enough to bind the rest of its
// body. A clump can span two bodies joined by a bridge of debris; seeded with both, each body
// bound its own particles and the pair passed for one remnant even when it flew apart.
std::vector<std::uint32_t> seed_core(const Particles& p, const std::vector<std::uint32_t>& clump,
                                     const std::vector<std::uint8_t>& taken) {
  const auto m = p.real(Field::mass);
  const auto x = p.vec(Field::position);
  std::vector<std::uint32_t> rest;
  for (std::uint32_t i : clump)
    if (!taken[i]) rest.push_back(i);
  if (rest.empty()) return rest;
  const std::array<double, 3> centre = shrinking_sphere_centre(p, rest);
  std::vector<std::pair<double, std::uint32_t>> by_distance;
  double total = 0;
  for (std::uint32_t i : rest) {
    const double dx = x.x[i] - centre[0], dy = x.y[i] - centre[1], dz = x.z[i] - centre[2];
    by_distance.emplace_back(dx * dx + dy * dy + dz * dz, i);
    total += m[i];
  }
  std::sort(by_distance.begin(), by_distance.end());
  std::vector<std::uint32_t> seed;
  double enclosed = 0;
  for (const auto& [d2, i] : by_distance) {
    if (enclosed >= 0.25 * total) break;
    seed.push_back(i);
    enclosed += m[i];
  }
  std::sort(seed.begin(), seed.end());
  return seed;
}

}  // namespace

RemnantResult find_remnants(const Particles& p, const RemnantOptions& opt) {
  if (!(opt.G > 0) || !std::isfinite(opt.G))
    throw InputError("--G", "gravitational constant must be positive, got " + std::to_string(opt.G));
  const std::size_t n = p.size();
  RemnantResult res;
  res.table.kind = "remnants";
  res.table.materials = materials_present(p);
  res.method = opt.potential ? *opt.potential
                             : (n <= opt.direct_limit ? PotentialMethod::direct : PotentialMethod::tree);
  if (!(opt.opening_angle > 0) || !(opt.opening_angle < 2))
    throw InputError("--opening-angle", "must be in (0, 2), got " + std::to_string(opt.opening_angle));
  const auto m = p.real(Field::mass);
  for (std::size_t i = 0; i < n; ++i) res.table.total_mass += m[i];

  const ClumpCatalogue clumps = find_clumps(p, opt.link, std::max<std::size_t>(opt.min_particles, 1));
  std::vector<std::uint8_t> taken(n, 0);  // in a remnant already
  std::vector<std::uint8_t> tried(clumps.members.size(), 0);
  std::vector<std::vector<std::uint32_t>> remnants;
  std::vector<int> iters;
  std::vector<double> e;

  while (remnants.size() < opt.max_remnants) {
    // 1. Seed: the clump with the most remaining mass (ties: the earlier, i.e. larger, clump).
    std::size_t best = SIZE_MAX;
    double best_mass = 0;
      for (std::size_t c = 0; c < clumps.members.size(); ++c) {
      if (tried[c]) continue;
      double mass = 0;
      std::size_t count = 0;
      for (std::uint32_t i : clumps.members[c])
        if (!taken[i]) {
          mass += m[i];
          ++count;
        }
      if (count >= opt.min_particles && mass > best_mass) {
        best = c;
        best_mass = mass;
      }
      // Clumps are sorted by mass: none later can beat best_mass once their full mass is lower.
      if (best != SIZE_MAX && clumps.table.groups[c].mass < best_mass) break;
    }
    if (best == SIZE_MAX) break;
    std::vector<std::uint32_t> members = seed_core(p, clumps.members[best], taken);
    std::vector<std::uint32_t> candidates;
    for (std::size_t i = 0; i < n; ++i)
      if (!taken[i]) candidates.push_back(static_cast<std::uint32_t>(i));

    // 2-4. Iterate to a fixed point, in stages (remnants.hpp, step 4): the two-body criterion
    // over every remaining particle; with the energy criterion, then its own fixed point over
    // that set (with the tree: the monopole's first, then the tree's).
    std::vector<std::pair<BoundCriterion, PotentialMethod>> stages{
        {BoundCriterion::miluphcuda, res.method}};
    if (opt.criterion == BoundCriterion::energy) {
      if (res.method == PotentialMethod::tree)
        stages.emplace_back(BoundCriterion::energy, PotentialMethod::monopole);
      stages.emplace_back(BoundCriterion::energy, res.method);
    }
    int it = 0;
    bool converged = false;
    for (std::size_t st = 0; st < stages.size(); ++st) {
      const auto [criterion, method] = stages[st];
      if (st == 1) candidates = members;  // the energy criterion only removes from the two-body set
      converged = false;
      while (it < opt.max_iterations && !members.empty()) {
        ++it;
        const Moments mo = moments(p, members);
        binding_energy(p, members, candidates, mo, opt, criterion, method, e);
        std::vector<std::uint32_t> next;
        for (std::size_t k = 0; k < candidates.size(); ++k)
          if (e[k] < 0) next.push_back(candidates[k]);
        const bool same = next == members;
        members = std::move(next);
        if (same) {
          converged = true;
          break;
        }
      }
    }
    // Dissolved: try the next seed. Otherwise the clump's other particles may seed again (a
    // clump can hold two bodies).
    if (members.size() < opt.min_particles) {
      tried[best] = 1;
      continue;
    }
    if (!converged) res.converged = false;
    for (std::uint32_t i : members) taken[i] = 1;

    // 6. Bound to an earlier remnant as a pair of point masses: it joins that one.
    bool merged = false;
    if (opt.merge_bound) {
      const Moments b = moments(p, members);
      for (std::size_t k = 0; k < remnants.size() && !merged; ++k) {
        auto& r = remnants[k];
        const Moments a = moments(p, r);
        double dv2 = 0, d2 = 0;
        for (std::size_t c = 0; c < 3; ++c) {
          dv2 += (a.V[c] - b.V[c]) * (a.V[c] - b.V[c]);
          d2 += (a.R[c] - b.R[c]) * (a.R[c] - b.R[c]);
        }
        const double mu = a.M * b.M / (a.M + b.M);
        if (0.5 * mu * dv2 - opt.G * a.M * b.M / std::sqrt(d2) < 0) {
          r.insert(r.end(), members.begin(), members.end());
          std::sort(r.begin(), r.end());
          merged = true;
          iters[k] += it;
        }
      }
    }
    if (!merged) {
      remnants.push_back(std::move(members));
      iters.push_back(it);
    }
  }

  // Summaries, most massive first (ties by count, then smallest ParticleID).
  std::vector<GroupSummary> summary;
  std::vector<std::int64_t> tiebreak;
  for (const auto& r : remnants) {
    summary.push_back(summarise_group(p, r, true));
    std::int64_t t = INT64_MAX;
    for (std::uint32_t i : r)
      t = std::min(t, p.has(Field::particle_id) ? p.integer(Field::particle_id)[i]
                                                : static_cast<std::int64_t>(i));
    tiebreak.push_back(t);
  }
  std::vector<std::size_t> order(remnants.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::make_tuple(-summary[a].mass, -static_cast<double>(summary[a].n_particles), tiebreak[a]) <
           std::make_tuple(-summary[b].mass, -static_cast<double>(summary[b].n_particles), tiebreak[b]);
  });
  res.remnant_id.assign(n, 0);
  Moments all;  // all remnants together, for the escaping mass
  double sx[3] = {0, 0, 0}, sv[3] = {0, 0, 0};
  for (std::size_t k = 0; k < order.size(); ++k) {
    GroupSummary s = summary[order[k]];
    s.id = static_cast<std::int64_t>(k + 1);
    s.mass_fraction = res.table.total_mass > 0 ? s.mass / res.table.total_mass : 0;
    for (std::uint32_t i : remnants[order[k]]) res.remnant_id[i] = s.id;
    all.M += s.mass;
    for (std::size_t c = 0; c < 3; ++c) {
      sx[c] += s.mass * s.com[c];
      sv[c] += s.mass * s.velocity[c];
    }
    res.table.groups.push_back(std::move(s));
  }
  for (std::size_t k = 0; k < order.size(); ++k) res.iterations.push_back(iters[order[k]]);
  double escaping = 0;
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  if (all.M > 0)
    for (std::size_t c = 0; c < 3; ++c) {
      all.R[c] = sx[c] / all.M;
      all.V[c] = sv[c] / all.M;
    }
  for (std::size_t i = 0; i < n; ++i) {
    if (res.remnant_id[i] != 0) continue;
    res.table.unbound_mass += m[i];
    double r2 = 0, v2 = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const int cc = static_cast<int>(c);
      r2 += (x[cc][i] - all.R[c]) * (x[cc][i] - all.R[c]);
      v2 += (v[cc][i] - all.V[c]) * (v[cc][i] - all.V[c]);
    }
    if (all.M == 0 || 0.5 * v2 - opt.G * all.M / std::sqrt(r2) > 0) escaping += m[i];
  }
  res.table.extra_totals = {{"escaping_mass", escaping}};
  return res;
}

}  // namespace sph::analysis
