// Self-gravity benchmark (sph/gravity/gravity.hpp): for 1e4, 1e5 and 1e6 particles (a uniform
// sphere, and a two-body set-up: spheres of mass 0.9 and 0.1 touching), the tree at theta in
// {0.3, 0.5, 0.7, 0.9} and the fmm at orders 2-6 and theta 0.4-0.7: RMS relative acceleration error
// against direct summation on a random sample of 1000 particles, interactions per particle, and
// time per particle (wall and CPU). Wendland C2 softening with h from the mean density (eta 1.487).
// G = M = R = 1. Usage: bench_gravity [max_n]   (default 1000000)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/gravity/softening.hpp"

namespace {
using sph::Field;
using sph::Particles;
using namespace sph::gravity;
constexpr double pi = 3.14159265358979323846;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Particles make(bool two_body, std::size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  Particles p(n);
  p.require(Field::position);
  p.require(Field::mass);
  p.require(Field::smoothing_length);
  auto x = p.vec(Field::position);
  auto m = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  for (std::size_t i = 0; i < n; ++i) {
    const bool second = two_body && u01(rng) < 0.1;
    const double rad = second ? std::cbrt(0.1 / 0.9) : 1.0;  // equal densities
    double a, b, c;
    do a = u(rng), b = u(rng), c = u(rng);
    while (a * a + b * b + c * c > 1);
    x.x[i] = rad * a + (second ? 1.0 + rad : 0.0);
    x.y[i] = rad * b;
    x.z[i] = rad * c;
    m[i] = 1.0 / static_cast<double>(n);
    const double rho = (two_body ? 0.9 : 1.0) / (4.0 / 3.0 * pi);
    h[i] = 1.487 * std::cbrt(m[i] / rho);
  }
  sph::sort_by_morton(p);
  return p;
}

void run(bool two_body, std::size_t n) {
  const Particles p = make(two_body, n);
  const auto x = p.vec(Field::position);
  const auto m = p.real(Field::mass);
  const auto h = p.real(Field::smoothing_length);
  // Direct reference on a sample (same softening: Wendland C2, the average of the pair's two
  // softened forces, PairSoftening::average).
  std::mt19937_64 rng(3);
  std::vector<std::size_t> sample(std::min<std::size_t>(1000, n));
  for (auto& s : sample) s = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  std::vector<std::array<double, 3>> ref(sample.size());
  const auto ns = static_cast<std::int64_t>(sample.size());
#pragma omp parallel for schedule(dynamic)
  for (std::int64_t s = 0; s < ns; ++s) {
    const std::size_t i = sample[static_cast<std::size_t>(s)];
    const double Hi = gamma_wendland_c2 * h[i];
    double ax = 0, ay = 0, az = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = x.x[i] - x.x[j], dy = x.y[i] - x.y[j], dz = x.z[i] - x.z[j];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double f = 0.5 * (wendland_c2_softening(r, Hi).f +
                              wendland_c2_softening(r, gamma_wendland_c2 * h[j]).f);
      ax -= m[j] * f * dx;
      ay -= m[j] * f * dy;
      az -= m[j] * f * dz;
    }
    ref[static_cast<std::size_t>(s)] = {ax, ay, az};
  }
  std::vector<double> ax(n), ay(n), az(n), pot(n);
  std::vector<GravityConfig> configs;
  for (const double theta : {0.3, 0.5, 0.7, 0.9}) {
    GravityConfig cfg;
    cfg.theta = theta;
    configs.push_back(cfg);
  }
  struct Fmm {
    int order;
    double theta;
    std::uint32_t leaf;
    double accuracy = 0;
  };
  for (const Fmm f : std::vector<Fmm>{{3, 0.5, 64},
                                      {4, 0.4, 64},
                                      {4, 0.5, 32},
                                      {4, 0.5, 64},
                                      {4, 0.5, 128},
                                      {4, 0.6, 64},
                                      {5, 0.6, 64},
                                      {6, 0.7, 64},
                                      {4, 0.8, 64, 1e-2},
                                      {4, 0.8, 64, 1e-3},
                                      {5, 0.8, 64, 1e-3}}) {
    GravityConfig cfg;
    cfg.mode = GravityMode::fmm;
    cfg.order = f.order;
    cfg.theta = f.theta;
    cfg.fmm_leaf_size = f.leaf;
    cfg.accuracy = f.accuracy;
    configs.push_back(cfg);
  }
  // The accuracy criterion's previous accelerations: the first solve's (the tree at 0.3).
  std::vector<double> px, py, pz;
  for (GravityConfig cfg : configs) {
    cfg.G = 1.0;
    const sph::ConstVec3Span prev =
        cfg.accuracy > 0 ? sph::ConstVec3Span{px, py, pz} : sph::ConstVec3Span{};
    const double t0 = now(), c0 = cpu();
    const GravityResult r = compute_gravity(x, m, h, cfg, sph::Vec3Span{ax, ay, az}, pot, prev);
    if (px.empty()) px = ax, py = ay, pz = az;
    const double wall = now() - t0, cputime = cpu() - c0;
    double e2 = 0;
    std::vector<double> errors(sample.size());
    for (std::size_t s = 0; s < sample.size(); ++s) {
      const std::size_t i = sample[s];
      const auto& a = ref[s];
      const double d0 = ax[i] - a[0], d1 = ay[i] - a[1], d2 = az[i] - a[2];
      const double rel2 = (d0 * d0 + d1 * d1 + d2 * d2) / (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      e2 += rel2;
      errors[s] = std::sqrt(rel2);
    }
    std::sort(errors.begin(), errors.end());
    const double p99 = errors[errors.size() * 99 / 100];
    const double nn = static_cast<double>(n);
    char solver[32];
    if (cfg.mode == GravityMode::fmm)
      std::snprintf(solver, sizeof solver, cfg.accuracy > 0 ? "fmm%d/%u/a%.0e" : "fmm%d/%u",
                    cfg.order, cfg.fmm_leaf_size, cfg.accuracy);
    else
      std::snprintf(solver, sizeof solver, "tree");
    std::printf(
        "%-9s %8zu %-15s %5.2f | %9.2e %9.2e | %7.0f %7.0f | %7.3f %7.3f %7.3f | %8.2f %8.2f | "
        "%8.3g\n",
        two_body ? "two-body" : "sphere", n, solver, cfg.theta,
        std::sqrt(e2 / static_cast<double>(sample.size())), p99,
        static_cast<double>(r.particle_interactions) / nn,
        static_cast<double>(r.multipole_interactions) / nn, r.seconds_tree, r.seconds_walk, wall,
        1e6 * wall / nn, 1e6 * cputime / nn, nn / cputime);
  }
}
}  // namespace

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  std::printf("bench_gravity: %d threads, compiler %s\n", omp_get_max_threads(),
#if defined(__clang__)
              "clang " __clang_version__
#else
              "gcc " __VERSION__
#endif
  );
  std::printf(
      "RMS, p99 = RMS and 99th percentile of the relative |a| error vs direct on 1000 random "
      "particles; ngb/mp = direct and\n"
      "multipole interactions per particle (fmm: cell pairs; fmmP/L: order P, leaf cells of L, aE: "
      "accuracy E); "
      "tree/walk/total in s (wall); us/p = wall and\n"
      "CPU microseconds per particle; p/cs = particles per CPU-second\n");
  std::printf("%-9s %8s %-15s %5s | %9s %9s | %7s %7s | %7s %7s %7s | %8s %8s | %8s\n", "set-up",
              "N", "solver", "theta", "RMS", "p99", "direct", "mp", "tree", "walk", "total", "us/p",
              "cpu us/p", "p/cs");
  for (const std::size_t n : {std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
    if (n > max_n) continue;
    for (const bool two : {false, true}) run(two, n);
  }
  return 0;
}
