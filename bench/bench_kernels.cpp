// Kernel evaluations per second for each kernel in 3D, through the same dispatch a physics
// loop uses (with_kernel once, then a branch-free inner loop over pairs). Distances are
// uniform in [0, 1.05 H) so about 14% of pairs fall outside the support, as in a neighbour
// loop that tests candidates from a cell. Prints one line per kernel: W only and W + dW/dr +
// dW/dh (kernel_eval). Single thread.
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "sph/kernels/kernels.hpp"

namespace {

using namespace sph::kernels;
using Clock = std::chrono::steady_clock;

template <class Loop>
double rate(Loop&& loop, std::size_t n_per_pass, double& sink) {
  int passes = 1;
  for (;;) {
    const auto t0 = Clock::now();
    for (int i = 0; i < passes; ++i) sink += loop();
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    if (dt > 0.3) return static_cast<double>(passes) * static_cast<double>(n_per_pass) / dt;
    passes *= 2;
  }
}

}  // namespace

int main() {
  constexpr std::size_t n = 1 << 16;
  const double h = 1.0;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> u(n);
  for (double& x : u) x = 1.05 * unit(rng);  // r / H
  double sink = 0.0;
  std::printf("%-14s %16s %22s\n", "kernel (3D)", "W [1e6/s]", "W,dW/dr,dW/dh [1e6/s]");
  for (KernelType t : all_kernel_types) {
    with_kernel<3>(t, [&](auto k) {
      using K = decltype(k);
      std::vector<double> r(n);
      for (std::size_t i = 0; i < n; ++i) r[i] = u[i] * support_radius<K>(h);
      const double w_rate = rate(
          [&] {
            double s = 0.0;
            for (double ri : r) s += kernel_W<K>(ri, h);
            return s;
          },
          n, sink);
      const double all_rate = rate(
          [&] {
            double s = 0.0;
            for (double ri : r) {
              const KernelValue v = kernel_eval<K>(ri, h);
              s += v.W + v.dWdr + v.dWdh;
            }
            return s;
          },
          n, sink);
      std::printf("%-14s %16.1f %22.1f\n", std::string(kernel_name(t)).c_str(), w_rate * 1e-6,
                  all_rate * 1e-6);
    });
  }
  std::printf("(checksum %.6e)\n", sink);
  return 0;
}
