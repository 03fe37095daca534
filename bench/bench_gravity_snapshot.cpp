// Gravity cost on a real particle set (issue 4): reads a snapshot (e.g. the 60k-particle
// two-body impact that bench/whole-step/run builds), solves the density loop once (Wendland C2,
// eta 1.487, as samples/giant-impact/scene.toml) for h, rho and Omega, then times
// compute_gravity in CPU seconds of the process (robust on a loaded machine; run it with
// OMP_NUM_THREADS=1 for per-core figures) for the pair-softening forms with and without the
// grad-h terms, at each opening angle. Prints the best of REPEAT calls (tree, zeta, walk: the
// solver's phases in wall seconds; total: CPU seconds) and the interactions per particle: soft
// = softened pairs (within the supports), near = pairs from leaves near the group (soft
// included), far = pairs from leaves opened by theta only (Newtonian), mp = multipoles.
// Usage: bench_gravity_snapshot SNAPSHOT [REPEAT=3] [THETA ...]   (default theta 0.5 0.7)
// Environment: LEAF_SIZE, GROUP_SIZE, SPLIT_RATIO override GravityConfig's leaf_size,
// group_size and group_split_ratio (SPLIT_RATIO also the density loop's search).
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace {
using namespace sph;
using namespace sph::gravity;

double cpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_gravity_snapshot SNAPSHOT [REPEAT=3] [THETA ...]\n");
    return 2;
  }
  const int repeat = argc > 2 ? std::atoi(argv[2]) : 3;
  std::vector<double> thetas;
  for (int a = 3; a < argc; ++a) thetas.push_back(std::atof(argv[a]));
  if (thetas.empty()) thetas = {0.5, 0.7};

  io::Snapshot s = io::read_snapshot(argv[1]);
  Particles& p = s.particles;
  for (Field f : {Field::velocity, Field::smoothing_length, Field::density, Field::grad_h,
                  Field::velocity_divergence, Field::velocity_curl, Field::neighbour_count})
    p.require(f);
  sort_by_morton(p);
  const char* split_env = std::getenv("SPLIT_RATIO");
  tree::NeighbourSearch search(tree::Boundary::open(), 16, 32,
                               split_env ? std::atof(split_env) : tree::default_split_ratio);
  scene::HydroConfig hydro;  // Wendland C2, eta 1.487
  const double c0 = cpu();
  const physics::DensityStats ds = physics::compute_density(p, search, hydro, 3);
  const double density_cpu = cpu() - c0;
  const std::size_t n = p.size();
  const double nn = static_cast<double>(n);
  std::printf("bench_gravity_snapshot: %s, %zu particles, %d threads; density loop %.3f CPU s "
              "(%.3g particles per CPU s; %zu passes, <= %zu iterations, %zu clamped)\n",
              argv[1], n, omp_get_max_threads(), density_cpu, nn / density_cpu, ds.passes,
              ds.max_iterations, ds.clamped);
  std::printf("%-5s %-22s | %8s %8s %8s %8s | %7s %7s %7s %7s | %9s\n", "theta", "softening",
              "tree", "zeta", "walk", "total", "soft", "near", "far", "mp", "p/cpu-s");
  const Particles& cp = p;
  std::vector<double> ax(n), ay(n), az(n), pot(n);
  struct Form {
    const char* name;
    PairSoftening pair;
    bool grad_h;
  };
  const Form forms[] = {{"max(H_i,H_j)", PairSoftening::max, false},
                        {"average", PairSoftening::average, false},
                        {"average + grad-h", PairSoftening::average, true}};
  for (const double theta : thetas) {
    for (const Form& f : forms) {
      GravityConfig cfg;
      cfg.theta = theta;
      cfg.pair = f.pair;
      if (const char* e = std::getenv("LEAF_SIZE"))
        cfg.leaf_size = static_cast<std::uint32_t>(std::atoi(e));
      if (const char* e = std::getenv("GROUP_SIZE"))
        cfg.group_size = static_cast<std::uint32_t>(std::atoi(e));
      if (const char* e = std::getenv("SPLIT_RATIO")) cfg.group_split_ratio = std::atof(e);
      GradHTerms gh;
      if (f.grad_h) {
        gh.omega = cp.real(Field::grad_h);
        gh.density = cp.real(Field::density);
        gh.kernel = hydro.kernel;
      }
      double best = 1e300;
      GravityResult r{};
      for (int k = 0; k < repeat; ++k) {
        const double t0 = cpu();
        const GravityResult rk = compute_gravity(cp.vec(Field::position), cp.real(Field::mass),
                                                 cp.real(Field::smoothing_length), cfg,
                                                 Vec3Span{ax, ay, az}, pot, {}, gh);
        const double t = cpu() - t0;
        if (t < best) best = t, r = rk;
      }
      // The phases are wall seconds; on one thread they track CPU seconds.
      std::printf("%-5.2f %-22s | %8.3f %8.3f %8.3f %8.3f | %7.0f %7.0f %7.0f %7.0f | %9.3g\n",
                  theta, f.name, r.seconds_tree, r.seconds_grad_h, r.seconds_walk, best,
                  static_cast<double>(r.softened_interactions) / nn,
                  static_cast<double>(r.near_interactions) / nn,
                  static_cast<double>(r.particle_interactions - r.near_interactions) / nn,
                  static_cast<double>(r.multipole_interactions) / nn, nn / best);
    }
  }
  return 0;
}
