// Neighbour search benchmark (sph/tree/neighbour_search.hpp). Prints, for 1e5 and 1e6
// particles, uniform and clustered (Plummer sphere), ~48 and ~100 neighbours, leaf sizes 16
// and 32: Morton sort, tree build, refit and walk times, the candidate efficiency (true pairs /
// candidates) and the pairs per second of a trivial density-like sum over the walk.
// Usage: bench_neighbours [max_n [leaf_size [group_size]]]   (default 1000000, several)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace {

using sph::Field;
using sph::Particles;
using sph::tree::NeighbourMode;
using sph::tree::NeighbourSearch;
constexpr double pi = 3.14159265358979323846;

// Process CPU time (all threads): the machine may be shared, and CPU seconds per pair are what
// the loops cost; wall times are printed too. Run with OMP_WAIT_POLICY=passive so that idle
// threads do not spin.
double cpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Positions and support radii H (passed as h with factor 1) giving ~ngb neighbours.
Particles make(bool clustered, std::size_t n, double ngb) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p(n);
  p.require(Field::position);
  p.require(Field::smoothing_length);
  p.require(Field::mass);
  p.require(Field::density);
  auto x = p.vec(Field::position);
  auto h = p.real(Field::smoothing_length);
  auto m = p.real(Field::mass);
  for (std::size_t i = 0; i < n; ++i) {
    double nd = static_cast<double>(n);
    if (!clustered) {
      x.x[i] = u(rng);
      x.y[i] = u(rng);
      x.z[i] = u(rng);
    } else {
      // Plummer sphere, a = 0.05, truncated at 0.5 (Aarseth, Henon & Wielen 1974 sampling).
      const double a = 0.05;
      double r = 0;
      do r = a / std::sqrt(std::pow(u(rng), -2.0 / 3.0) - 1.0);
      while (r > 0.5);
      const double ct = 2 * u(rng) - 1, ph = 2 * pi * u(rng), st = std::sqrt(1 - ct * ct);
      x.x[i] = 0.5 + r * st * std::cos(ph);
      x.y[i] = 0.5 + r * st * std::sin(ph);
      x.z[i] = 0.5 + r * ct;
      nd = 3.0 * static_cast<double>(n) / (4 * pi * a * a * a) * std::pow(1 + r * r / (a * a), -2.5);
    }
    h[i] = std::cbrt(3.0 * ngb / (4 * pi * nd));
    m[i] = 1.0 / static_cast<double>(n);
  }
  return p;
}

void run(bool clustered, std::size_t n, double ngb, std::uint32_t leaf, std::uint32_t group) {
  Particles p = make(clustered, n, ngb);
  double t0 = now();
  sph::sort_by_morton(p);
  const double t_sort = now() - t0;
  const auto x = std::as_const(p).vec(Field::position);
  const auto h = std::as_const(p).real(Field::smoothing_length);
  const auto m = std::as_const(p).real(Field::mass);
  auto rho = p.real(Field::density);
  NeighbourSearch ns(sph::tree::Boundary::open(), leaf, group);
  double t_build = 1e30, t_refit = 1e30, t_walk = 1e30, t_sum = 1e30, c_build = 1e30,
         c_walk = 1e30, c_sum = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    t0 = now();
    double c0 = cpu();
    ns.build(x, h, 1.0);
    t_build = std::min(t_build, now() - t0);
    c_build = std::min(c_build, cpu() - c0);
    t0 = now();
    ns.refit(x, h, 1.0);
    t_refit = std::min(t_refit, now() - t0);
  }
  std::uint64_t candidates = 0;
  for (int rep = 0; rep < 2; ++rep) {
    std::uint64_t c = 0;
    t0 = now();
    const double c0 = cpu();
    ns.for_each_group(NeighbourMode::gather,
                      [&](std::uint32_t first, std::uint32_t last,
                          std::span<const std::uint32_t> cand) {
                        const std::uint64_t k = cand.size() * (last - first);
#pragma omp atomic
                        c += k;
                      });
    t_walk = std::min(t_walk, now() - t0);
    c_walk = std::min(c_walk, cpu() - c0);
    candidates = c;
  }
  // A trivial density-like sum: rho_i = sum_j m_j (1 - r^2/H^2)^3 over |r_ij| < H_i.
  std::uint64_t pairs = 0;
  for (int rep = 0; rep < 2; ++rep) {
    std::uint64_t np = 0;
    t0 = now();
    const double c0 = cpu();
    ns.for_each_group(NeighbourMode::gather, [&](std::uint32_t first, std::uint32_t last,
                                                 std::span<const std::uint32_t> cand) {
      std::uint64_t local = 0;
      for (std::uint32_t i = first; i < last; ++i) {
        const double xi = x.x[i], yi = x.y[i], zi = x.z[i];
        const double H2 = h[i] * h[i], inv = 1.0 / H2;
        double sum = 0;
        std::uint64_t cnt = 0;
        for (const std::uint32_t j : cand) {
          const double dx = xi - x.x[j], dy = yi - x.y[j], dz = zi - x.z[j];
          const double r2 = dx * dx + dy * dy + dz * dz;
          const double q = std::max(0.0, 1.0 - r2 * inv);
          sum += m[j] * q * q * q;
          cnt += r2 < H2 ? 1u : 0u;
        }
        rho[i] = sum;
        local += cnt;
      }
#pragma omp atomic
      np += local;
    });
    t_sum = std::min(t_sum, now() - t0);
    c_sum = std::min(c_sum, cpu() - c0);
    pairs = np;
  }
  const double nn = static_cast<double>(n);
  std::printf("%-9s %8zu %5.0f %3u/%-3u | %6.1f %6.1f %6.1f %6.1f | %7.1f %7.1f %7.1f %7.1f | %6.1f "
              "%5.3f | %9.3g %8.3g\n",
              clustered ? "plummer" : "uniform", n, static_cast<double>(pairs) / nn, leaf, group,
              1e3 * t_sort, 1e3 * t_build, 1e3 * c_build, 1e3 * t_refit, 1e3 * t_walk, 1e3 * c_walk,
              1e3 * t_sum, 1e3 * c_sum,
              static_cast<double>(candidates) / nn,
              static_cast<double>(pairs) / static_cast<double>(candidates),
              static_cast<double>(pairs) / c_sum, static_cast<double>(n) / c_sum);
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  std::printf("bench_neighbours: %d threads, compiler %s\n", omp_get_max_threads(),
#if defined(__clang__)
              "clang " __clang_version__
#else
              "gcc " __VERSION__
#endif
  );
  std::printf("times in ms (best of repeats), wall and process CPU (.cpu); gather mode;\n"
              "'sum' = walk + density-like sum; cand/i = candidates tested per particle; eff =\n"
              "true pairs / candidates; pairs/cs, parts/cs = per CPU-second (sum phase)\n");
  std::printf("%-9s %8s %5s %7s | %6s %6s %6s %6s | %7s %7s %7s %7s | %6s %5s | %9s %8s\n",
              "dist", "N", "ngb", "lf/grp", "sort", "build", "b.cpu", "refit", "walk", "w.cpu",
              "sum", "s.cpu", "cand/i", "eff", "pairs/cs", "parts/cs");
  std::vector<std::pair<std::uint32_t, std::uint32_t>> configs{{16, 0}, {8, 32}, {16, 32},
                                                                {16, 48}, {16, 64}};
  if (argc > 2) configs = {{static_cast<std::uint32_t>(std::atoi(argv[2])),
                            static_cast<std::uint32_t>(argc > 3 ? std::atoi(argv[3]) : 32)}};
  for (const std::size_t n : {std::size_t{100000}, std::size_t{1000000}}) {
    if (n > max_n) continue;
    for (const bool clustered : {false, true})
      for (const double ngb : {48.0, 100.0})
        for (const auto& [leaf, group] : configs) run(clustered, n, ngb, leaf, group);
  }
  return 0;
}
