// Hydro benchmark (issue 3, "Benchmark"): density (with the h-rho Newton iteration), an
// ideal-gas EOS and the grad-h momentum/energy equations with Monaghan viscosity, through the
// library's own functions (physics::compute_density, physics::compute_hydro_forces), on a
// periodic 3D cubic lattice with 10% jitter (glass-like), for 1e5 and 1e6 particles, cubic
// spline (~48 neighbours, eta 1.2348) and Wendland C2 (~100, eta 1.487).
//
// Each configuration runs a warm-up step (h converges from the lattice guess), then `steps`
// timed steps in which the particles drift by ~1% of the spacing, so that h from the previous
// step is the guess (as in a run). A step = Morton sort + density (tree build included) + EOS +
// forces. Printed per configuration: CPU seconds by phase (the fastest of the timed steps), particle-updates per second per
// core (one update = density + EOS + force for one particle; "step" also counts sort and
// tree), interactions per CPU second (density pairs + force pairs), bytes per particle
// (Particles::bytes_per_particle + tree nodes + walk groups) and the ratio to SWIFT's
// measured 1.7-1.8e5 (planetary scheme) and 1.8-2.0e5 (SPHENIX) updates/s/core on this kind
// of machine (2 threads, 74k/249k Sod 3D lattice).
//
// CPU time (all threads, CLOCK_PROCESS_CPUTIME_ID) is used because the machine may be shared;
// run with OMP_WAIT_POLICY=passive so that idle threads do not spin and inflate it.
// Usage: bench_hydro [max_n [steps [leaf_size [group_size]]]]   (default 1000000 3 16 32)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/forces.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace {

using sph::Field;
using sph::Particles;
namespace physics = sph::physics;

constexpr double swift_planetary = 1.75e5;  // midpoints of 1.7-1.8e5 and 1.8-2.0e5
constexpr double swift_sphenix = 1.9e5;
constexpr double gamma_gas = 5.0 / 3.0;

double cpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Clock {
  double c0 = cpu(), w0 = now();
  std::pair<double, double> lap() {
    const double c = cpu(), w = now();
    std::pair<double, double> r{c - c0, w - w0};
    c0 = c;
    w0 = w;
    return r;
  }
};

// Periodic unit box, side^3 lattice, jitter 0.1 spacing; uniform rho = 1, P = 1 (u from the
// ideal gas), velocities random with |v| ~ 0.1 c so that half the pairs approach (viscosity on).
Particles make(std::size_t side, double eta) {
  const std::size_t n = side * side * side;
  const double dx = 1.0 / static_cast<double>(side);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Particles p(n);
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::pressure, Field::sound_speed})
    p.require(f);
  auto x = p.vec(Field::position);
  auto v = p.vec(Field::velocity);
  auto m = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  auto ue = p.real(Field::internal_energy);
  const double c0 = std::sqrt(gamma_gas);
  std::size_t k = 0;
  for (std::size_t a = 0; a < side; ++a)
    for (std::size_t b = 0; b < side; ++b)
      for (std::size_t c = 0; c < side; ++c, ++k) {
        auto place = [&](std::size_t q) {
          double s = (static_cast<double>(q) + 0.5 + 0.1 * u(rng)) * dx;
          return s < 0 ? s + 1 : (s >= 1 ? s - 1 : s);
        };
        x.x[k] = place(a);
        x.y[k] = place(b);
        x.z[k] = place(c);
        v.x[k] = 0.1 * c0 * u(rng);
        v.y[k] = 0.1 * c0 * u(rng);
        v.z[k] = 0.1 * c0 * u(rng);
        m[k] = 1.0 / static_cast<double>(n);
        h[k] = eta * dx;
        ue[k] = 1.0 / ((gamma_gas - 1) * 1.0);
      }
  return p;
}

void eos(Particles& p) {
  const auto rho = std::as_const(p).real(Field::density);
  const auto u = std::as_const(p).real(Field::internal_energy);
  auto P = p.real(Field::pressure);
  auto c = p.real(Field::sound_speed);
  const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    P[i] = (gamma_gas - 1) * rho[i] * u[i];
    c[i] = std::sqrt(gamma_gas * P[i] / rho[i]);
  }
}

void drift(Particles& p, double dt) {
  auto x = p.vec(Field::position);
  const auto v = std::as_const(p).vec(Field::velocity);
  const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      double s = x[c][i] + v[c][i] * dt;
      x[c][i] = s < 0 ? s + 1 : (s >= 1 ? s - 1 : s);
    }
}

struct Row {
  std::string kernel;
  std::size_t n;
  double ngb, iters, passes;
  double sort0;                          // first sort, from lattice (row-major) order
  double sort, tree, dens, eos, force;  // CPU seconds per step
  double pairs;                   // interactions per step (density + force)
  double bytes;
};

std::uint32_t leaf_size = 16, group_size = 32;

Row run(sph::kernels::KernelType type, double eta, std::size_t side, int steps) {
  Particles p = make(side, eta);
  const std::size_t n = p.size();
  sph::scene::HydroConfig hc;
  hc.kernel = type;
  hc.eta = eta;
  sph::scene::ArtificialViscosityConfig av;
  physics::ForceConfig fc;
  fc.hydro = &hc;
  fc.viscosity = &av;
  fc.dimension = 3;
  sph::tree::NeighbourSearch search(sph::tree::Boundary::periodic_box({0, 0, 0}, {1, 1, 1}),
                                   leaf_size, group_size);
  const double c0 = std::sqrt(gamma_gas);
  const double dt = 0.01 / static_cast<double>(side) / (0.1 * c0);  // ~1% spacing per step
  Row row{std::string(sph::kernels::kernel_name(type)), n, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int s = 0; s <= steps; ++s) {
    Clock clk;
    sph::sort_by_morton(p);
    const double t_sort = clk.lap().first;
    if (s == 0) row.sort0 = t_sort;
    const auto ds = physics::compute_density(p, search, hc, 3);
    const double t_dens = clk.lap().first;
    eos(p);
    const double t_eos = clk.lap().first;
    const auto fs = physics::compute_hydro_forces(p, search, fc);
    const double t_force = clk.lap().first;
    // The tree is built inside compute_density; time the same build alone to split it off.
    search.build(std::as_const(p).vec(Field::position),
                 std::as_const(p).real(Field::smoothing_length),
                 sph::kernels::kernel_gamma(type, 3) * 1.1);
    const double t_tree = clk.lap().first;
    if (s > 0) {
      // Per phase the fastest of the timed steps: the machine may be shared, and the fastest
      // repeat is the least disturbed one.
      auto best = [&](double& acc, double t) { acc = s == 1 ? t : std::min(acc, t); };
      best(row.sort, t_sort);
      best(row.tree, t_tree);
      best(row.dens, t_dens - t_tree);
      best(row.eos, t_eos);
      best(row.force, t_force);
      row.pairs += static_cast<double>(ds.pairs + fs.pairs) / steps;
      row.iters = std::max(row.iters, static_cast<double>(ds.max_iterations));
      row.passes = std::max(row.passes, static_cast<double>(ds.passes));
      row.ngb += static_cast<double>(ds.pairs) / static_cast<double>(n) / steps;
    }
    drift(p, dt);
  }
  const auto& tree = search.tree();
  row.bytes = static_cast<double>(p.bytes_per_particle()) +
              static_cast<double>((tree.nodes().size() + search.group_count()) *
                                  sizeof(sph::tree::Node) +
                                  tree.leaves().size() * sizeof(std::uint32_t)) /
                  static_cast<double>(n);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 3;
  if (argc > 3) leaf_size = static_cast<std::uint32_t>(std::atoi(argv[3]));
  if (argc > 4) group_size = static_cast<std::uint32_t>(std::atoi(argv[4]));
  const int threads = omp_get_max_threads();
  std::printf(
      "bench_hydro: %d threads, %d timed steps per row, leaf %u, group %u, CPU seconds per "
      "step\n",
      threads, steps, leaf_size, group_size);
  std::printf("%-12s %8s %5s %4s %4s | %6s %6s %6s %6s %6s %6s | %9s %9s %9s | %7s %5s %5s\n",
              "kernel", "N", "ngb", "it", "pass", "sort0", "sort", "tree", "dens", "eos", "force", "upd/s/c",
              "step/s/c", "int/s/c", "B/part", "xPlan", "xSPHX");
  for (const std::size_t side : {std::size_t{46}, std::size_t{100}}) {
    if (side * side * side > max_n * 11 / 10) continue;
    for (const auto& [type, eta] :
         {std::pair{sph::kernels::KernelType::cubic_spline, 1.2348},
          std::pair{sph::kernels::KernelType::wendland_c2, 1.487}}) {
      const Row r = run(type, eta, side, steps);
      const double nd = static_cast<double>(r.n);
      const double upd = nd / (r.tree + r.dens + r.eos + r.force);
      const double step = nd / (r.sort + r.tree + r.dens + r.eos + r.force);
      std::printf(
          "%-12s %8zu %5.1f %4.1f %4.1f | %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f | %9.3g %9.3g %9.3g | %7.0f "
          "%5.2f %5.2f\n",
          r.kernel.c_str(), r.n, r.ngb, r.iters, r.passes, r.sort0, r.sort, r.tree, r.dens, r.eos, r.force, upd,
          step, r.pairs / (r.sort + r.tree + r.dens + r.eos + r.force), r.bytes, step / swift_planetary,
          step / swift_sphenix);
      std::fflush(stdout);
    }
  }
  std::printf(
      "upd/s/c = N / CPU s of tree+density+EOS+forces (dens excludes the tree build, timed "
      "alone); step/s/c adds the Morton sort (sort0: the first, unsorted one; sort: later steps). xPlan, xSPHX: step/s/c over SWIFT's %.3g (planetary) and %.3g (SPHENIX) "
      "updates/s/core. it = most Newton iterations, pass = tree walks.\n",
      swift_planetary, swift_sphenix);
  return 0;
}
