// Strength benchmark (issue 21): what [strength] costs on top of the hydro step, through the
// library's own functions, on a basalt ball (FCC lattice, Wendland C2, eta 1.487, ~100
// neighbours) under a random small velocity field: the continuity-density pass
// (physics::compute_density), the hydro force loop (physics::compute_hydro_forces) and the
// strength stage (physics::compute_strength: the correction walk with the velocity gradient
// and the staged S, then the stress force and work), each timed alone (the fastest of `steps`
// calls), plus the yield limit (physics::limit_stress). Printed per size: CPU seconds and
// particle-updates per CPU second of each, and the strength stage's cost relative to the
// hydro forces. Then [fracture]: drawing the flaws (seeding.hpp, once per run), the fracture
// stage (physics::compute_fracture: strain, activation, damage rate per particle) and the
// damage cap (physics::limit_damage), under a tension that activates flaws.
// CPU time (all threads) as bench_hydro; run with OMP_WAIT_POLICY=passive.
// Usage: bench_strength [max_n [steps]]   (default 1000000 3)
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <random>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/eos/materials.hpp"
#include "sph/icgen/lattice.hpp"
#include "sph/physics/fracture/fracture.hpp"
#include "sph/physics/fracture/seeding.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/equation_of_state.hpp"
#include "sph/physics/hydro/forces.hpp"
#include "sph/physics/strength/strength.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace {

using sph::Field;
using sph::Particles;
namespace physics = sph::physics;

double cpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <class F>
double fastest(int steps, F&& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < steps; ++s) {
    const double t0 = cpu();
    f();
    best = std::min(best, cpu() - t0);
  }
  return best;
}

Particles basalt_ball(std::size_t target) {
  // FCC: 4 points per cell; a ball of radius 1 m holds (4 pi / 3) 4 / a^3 of them.
  const double a = std::cbrt(4.0 * 4.18879 / static_cast<double>(target));
  const auto n = static_cast<std::size_t>(std::ceil(2.0 / a)) + 1;
  const double half = 0.5 * static_cast<double>(n) * a;
  const sph::icgen::LatticeSpec ls{{-half, -half, -half}, {n, n, n}, a};
  std::vector<std::array<double, 3>> pts;
  for (const auto& q : sph::icgen::fcc_lattice(ls))
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] <= 1.0) pts.push_back(q);
  Particles p(pts.size());
  for (Field f : {Field::position,
                  Field::velocity,
                  Field::mass,
                  Field::smoothing_length,
                  Field::internal_energy,
                  Field::material_id,
                  Field::density,
                  Field::pressure,
                  Field::sound_speed,
                  Field::grad_h,
                  Field::velocity_divergence,
                  Field::velocity_curl,
                  Field::neighbour_count,
                  Field::acceleration,
                  Field::internal_energy_rate,
                  Field::signal_velocity,
                  Field::deviatoric_stress,
                  Field::deviatoric_stress_rate,
                  Field::density_rate,
                  Field::particle_id})
    p.require(f);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double m = 2700 * a * a * a / 4;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      p.vec(Field::position)[c][i] = pts[i][static_cast<std::size_t>(c)];
      p.vec(Field::velocity)[c][i] = u(rng);
    }
    p.real(Field::mass)[i] = m;
    p.real(Field::density)[i] = 2700;
    p.real(Field::smoothing_length)[i] = 1.487 * std::cbrt(m / 2700);
    p.integer(Field::material_id)[i] = 103;
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
    for (int c = 0; c < 6; ++c) p.component(Field::deviatoric_stress, c)[i] = 1e6 * u(rng);
  }
  sph::sort_by_morton(p);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 3;
  const sph::eos::Materials mats = sph::eos::Materials::with_builtins();
  physics::HydroConfig hydro;
  hydro.density_estimate = physics::DensityEstimate::continuity;
  const physics::StrengthConfig cfg;
  const physics::SolidMaterials solids(mats, {103}, cfg, "bench");
  const physics::ArtificialViscosityConfig av;
  std::printf("bench_strength: %d threads, basalt ball, Wendland C2, continuity density\n",
              omp_get_max_threads());
  for (std::size_t n = 100000; n <= max_n; n *= 10) {
    Particles p = basalt_ball(n);
    const double N = static_cast<double>(p.size());
    sph::tree::NeighbourSearch search;
    // A step of the run's kind: the staged density and S over 1e-7 s from their step's
    // beginning (core/fields.hpp), with the half-step velocities (each call the same result).
    const std::vector<double> step(p.size(), 1e-7);
    for (Field f : {Field::velocity_half, Field::density_half, Field::deviatoric_stress_half})
      p.require(f);
    for (int c = 0; c < 3; ++c) {
      const auto v = p.component(Field::velocity, c);
      std::copy(v.begin(), v.end(), p.component(Field::velocity_half, c).begin());
    }
    {
      const auto rho = p.real(Field::density);
      std::copy(rho.begin(), rho.end(), p.real(Field::density_half).begin());
      for (int c = 0; c < 6; ++c) {
        const auto S = p.component(Field::deviatoric_stress, c);
        std::copy(S.begin(), S.end(), p.component(Field::deviatoric_stress_half, c).begin());
      }
    }
    const double t_density =
        fastest(steps, [&] { physics::compute_density(p, search, hydro, 3, {}, step); });
    physics::update_equation_of_state(p, mats, false);
    physics::ForceConfig fc;
    fc.hydro = &hydro;
    fc.viscosity = &av;
    const double t_forces = fastest(steps, [&] { physics::compute_hydro_forces(p, search, fc); });
    std::vector<double> dt(p.size());
    physics::StrengthStats st;
    const double t_strength = fastest(steps, [&] {
      st = physics::compute_strength(p, search, cfg, solids, hydro, 3, {}, dt, step);
    });
    // With Monaghan's artificial stress (from the kernel-smoothed stress: one more pass).
    physics::StrengthConfig cfg_art = cfg;
    cfg_art.artificial_stress = 0.3;
    const double t_art = fastest(steps, [&] {
      physics::compute_strength(p, search, cfg_art, solids, hydro, 3, {}, dt, step);
    });
    const double t_yield =
        fastest(steps, [&] { physics::limit_stress(p, Field::deviatoric_stress, cfg, solids); });
    std::printf(
        "N = %.0f: density %.3f s (%.3g /s), forces %.3f s (%.3g /s), strength %.3f s "
        "(%.3g /s; %.0f solid pairs per particle, %zu uncorrected), yield limit %.4f s; "
        "strength / forces = %.2f; with artificial stress %.3f s (%.2f of strength)\n",
        N, t_density, N / t_density, t_forces, N / t_forces, t_strength, N / t_strength,
        static_cast<double>(st.pairs) / N, st.uncorrected, t_yield, t_strength / t_forces, t_art,
        t_art / t_strength);
    for (Field f : physics::fracture_fields) p.require(f);
    std::size_t flaws = 0;
    const double t0 = cpu();
    flaws = physics::fracture::seed_flaws_by_material(p, mats, 1, "bench");
    const double t_seed = cpu() - t0;
    for (double& P : p.real(Field::pressure)) P = -2e7;  // eps ~ 4e-4: most flaws active
    const physics::FractureConfig fcfg;
    physics::FractureStats fs;
    const double t_fracture = fastest(
        steps, [&] { fs = physics::compute_fracture(p, solids, cfg, fcfg, 1.936492, {}, dt); });
    const double t_cap = fastest(steps, [&] { physics::limit_damage(p, Field::damage_cuberoot); });
    std::printf(
        "N = %.0f: fracture: %zu flaws drawn in %.3f s; stage %.4f s (%.3g /s, %zu damaging), "
        "damage cap %.4f s; stage / forces = %.3f\n",
        N, flaws, t_seed, t_fracture, N / t_fracture, fs.damaging, t_cap, t_fracture / t_forces);
  }
}
