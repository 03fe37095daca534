// Neighbour-search cost on a real particle set: reads a snapshot (its smoothing lengths as
// written), builds the search with Wendland C2's support H = gamma h (as the giant-impact
// scene), and for the gather and symmetric walks prints: the wall time of the walk together
// with a plain scalar distance test over every candidate (search plus brute pair test, not the
// physics' vectorised loops); the candidates; the distance tests the hydro loops do (each
// particle of a group against every candidate of the group: sum over groups of size x
// candidates); the true pairs; and how much of the distance tests come from groups whose
// largest H exceeds 4 x their smallest (groups mixing compact matter with sparse debris, where
// the widest member sets the list for all).
// Usage: bench_neighbours_snapshot SNAPSHOT [GROUP_SIZE=32 [SPLIT_RATIO=1.5]]
// (SPLIT_RATIO: NeighbourSearch's split of mixed groups; 0 = none)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/kernels/kernel_shapes.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace {
using namespace sph;
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_neighbours_snapshot SNAPSHOT [GROUP_SIZE=32 [SPLIT_RATIO=1.5]]\n");
    return 2;
  }
  const auto group_size = static_cast<std::uint32_t>(argc > 2 ? std::atoi(argv[2]) : 32);
  const double split_ratio = argc > 3 ? std::atof(argv[3]) : tree::default_split_ratio;
  io::Snapshot s = io::read_snapshot(argv[1]);
  Particles& p = s.particles;
  sort_by_morton(p);
  const std::size_t n = p.size();
  const Particles& cp = p;
  const ConstVec3Span x = cp.vec(Field::position);
  const std::span<const double> h = cp.real(Field::smoothing_length);
  const double gamma = kernels::WendlandC2<3>::gamma;
  tree::NeighbourSearch search(tree::Boundary::open(), 16, group_size, split_ratio);
  const double t0 = now();
  search.build(x, h, gamma);
  const double t_build = now() - t0;
  std::printf("bench_neighbours_snapshot: %s, %zu particles, %zu groups of <= %u (split ratio %g), "
              "%d threads, tree build %.3f s\n",
              argv[1], n, search.group_count(), group_size, split_ratio, omp_get_max_threads(),
              t_build);
  std::printf("%-9s | %11s %11s %13s %11s %7s | %s\n", "mode", "walk+test s", "candidates",
              "dist. tests", "true pairs", "eff.", "share of tests in groups H_max > 4 H_min");
  for (const auto mode : {tree::NeighbourMode::gather, tree::NeighbourMode::symmetric}) {
    const bool gather = mode == tree::NeighbourMode::gather;
    std::uint64_t cand = 0, tests = 0, pairs = 0, mixed_tests = 0, mixed_groups = 0;
    const double w0 = now();
    const auto ng = static_cast<std::int64_t>(search.group_count());
#pragma omp parallel reduction(+ : cand, tests, pairs, mixed_tests, mixed_groups)
    {
      std::vector<std::uint32_t> c, st;
#pragma omp for schedule(dynamic, 8)
      for (std::int64_t g = 0; g < ng; ++g) {
        search.candidates(static_cast<std::size_t>(g), mode, c, st);
        const tree::Node& grp = search.group(static_cast<std::size_t>(g));
        double hmin = 1e300;
        for (std::uint32_t i = grp.first; i < grp.last; ++i) {
          hmin = std::min(hmin, gamma * h[i]);
          const double hi = gamma * h[i];
          for (const std::uint32_t j : c) {
            const double dx = x.x[i] - x.x[j], dy = x.y[i] - x.y[j], dz = x.z[i] - x.z[j];
            const double r = gather ? hi : std::max(hi, gamma * h[j]);
            pairs += dx * dx + dy * dy + dz * dz < r * r ? 1u : 0u;
          }
        }
        const std::uint64_t t = static_cast<std::uint64_t>(grp.count()) * c.size();
        cand += c.size();
        tests += t;
        if (grp.h_max > 4 * hmin) mixed_tests += t, ++mixed_groups;
      }
    }
    const double w = now() - w0;
    std::printf("%-9s | %11.3f %11.4g %13.4g %11.4g %7.3f | %.3f (%llu groups)\n",
                gather ? "gather" : "symmetric", w, static_cast<double>(cand),
                static_cast<double>(tests), static_cast<double>(pairs),
                static_cast<double>(pairs) / static_cast<double>(tests),
                static_cast<double>(mixed_tests) / static_cast<double>(tests),
                static_cast<unsigned long long>(mixed_groups));
  }
  return 0;
}
