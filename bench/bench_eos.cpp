// EOS evaluations per second through Materials::state(id, rho, u) (the hot-loop call): ideal
// gas, Tillotson granite (mixed regions), a tabulated material (a 200 x 200 table generated
// from Tillotson granite, written and read back), and a mixed-material particle set.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "sph/eos/materials.hpp"
#include "sph/eos/sesame_table.hpp"

namespace {

double run(const sph::eos::Materials& m, const std::vector<std::int64_t>& ids,
           const std::vector<double>& rho, const std::vector<double>& u, int reps, double& sink) {
  const auto t0 = std::chrono::steady_clock::now();
  double acc = 0;
  for (int r = 0; r < reps; ++r)
    for (std::size_t i = 0; i < rho.size(); ++i) {
      const auto s = m.state(ids[i], rho[i], u[i]);
      acc += s.P + s.c;
    }
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sink += acc;
  return static_cast<double>(rho.size()) * reps / dt;
}

}  // namespace

int main() {
  auto mats = sph::eos::Materials::with_builtins();
  // Table from Tillotson granite on 200 x 200 (rho, T).
  const int n = 200;
  std::vector<double> rho_g, T_g, u, P, c, s;
  for (int i = 0; i < n; ++i) rho_g.push_back(100.0 * std::pow(200.0, i / double(n - 1)));
  for (int j = 0; j < n; ++j) T_g.push_back(1.0 * std::pow(1e5, j / double(n - 1)));
  for (double r : rho_g)
    for (double t : T_g) {
      const double e = mats.internal_energy(101, r, t);
      const auto st = mats.state(101, r, e);
      u.push_back(e);
      P.push_back(st.P);
      c.push_back(st.c);
      s.push_back(0.0);
    }
  const auto path = (std::filesystem::temp_directory_path() / "bench_eos_table.txt").string();
  sph::eos::write_sesame_table(path, "granite_table", rho_g, T_g, u, P, c, s);
  mats.configure(300, {{"table", path}}, "bench");
  std::filesystem::remove(path);

  const std::size_t N = 1 << 20;
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> fr(0.5, 2.0), lu(std::log(1e3), std::log(3e7));
  std::vector<double> rho(N), uu(N);
  for (std::size_t i = 0; i < N; ++i) {
    rho[i] = 2680 * fr(gen);
    uu[i] = std::exp(lu(gen));
  }
  std::vector<std::int64_t> id0(N, 0), id101(N, 101), id300(N, 300), mixed(N);
  const std::int64_t pick[3] = {100, 101, 300};
  for (std::size_t i = 0; i < N; ++i) mixed[i] = pick[gen() % 3];

  double sink = 0;
  const int reps = 10;
  std::printf("bench_eos: %zu states x %d repetitions, one thread, Materials::state(id, rho, u)\n", N, reps);
  std::printf("  ideal gas (0)            %10.3e evaluations/s\n", run(mats, id0, rho, uu, reps, sink));
  std::printf("  Tillotson granite (101)  %10.3e evaluations/s\n", run(mats, id101, rho, uu, reps, sink));
  std::printf("  table 200x200 (300)      %10.3e evaluations/s\n", run(mats, id300, rho, uu, reps, sink));
  std::printf("  mixed 100/101/300        %10.3e evaluations/s\n", run(mats, mixed, rho, uu, reps, sink));
  std::printf("  (checksum %g)\n", sink);
  return 0;
}
