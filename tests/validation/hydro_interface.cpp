// The interface density estimate ([hydro] density_estimate = "interface",
// physics/hydro/interface.hpp) at a planar two-material jump with a known exact density, and
// what it must leave alone.
//
// The slabs: a periodic box 4 x 2 x 2, material A on x in [0, 2), material B on x in [2, 4):
// two plane interfaces (x = 2 and x = 0 = 4), density ratio rho_A / rho_B = (7/5)^3 = 2.744
// (iron/granite-like), Wendland C2, eta = 1.487 (~100 neighbours, the planetary set-up), h from
// the standard estimate as the scheme does.
//  - "one lattice": a single cubic lattice (spacing 1/7) with masses m_A = 2.744 m_B;
//  - "two lattices": equal-mass particles on two cubic lattices, spacing 1/7 in A and 1/5 in B
//    (14 and 10 cells across the 2 x 2 cross-section, so both are periodic): the planetary case.
//
// Tests and their tolerances:
//  - PlanarJumpDensity: (i) the library's interface densities are the fixed point of
//    rho_i = S_i / (1 - F_i) computed here by brute force, to 1e-5 (the sweeps stop at a relative
//    change of 1e-6 and contract by F/(1-F) < 0.5); (ii) every particle's interface density is
//    within the a-priori bound of the estimate's discretisation error: linearised,
//    e_i = (delta_i - sum_foreign V_j W_ij e_j) / (1 - F_i) with delta_i = sum_j V_j W_ij - 1 the
//    partition-of-unity residual of the particles (exact volumes V_j = m_j / rho_j, computed
//    here), so max|e| <= max|delta/(1-F)| / (1 - kappa), kappa = max F/(1-F); the bound is
//    1.9% (one lattice: +0.37% in the uniform lattice, as the standard estimate there, up to
//    1.3% next to the jump where h follows the smoothed standard density) and 4.1% (two
//    lattices: 2.8% next to the jump, where two arrangements meet), and must stay below 2% and
//    5%; measured 1.3% and 3.5%, where the standard estimate is off by 38% and 41% (more than
//    10% asserted);
//  - SingleMaterialUnchanged: with one material the interface estimate is the standard one bit
//    for bit (density, grad-h terms, accelerations and du/dt), and sphrun runs of the 3D Sod tube
//    and the Sedov blast with density_estimate = "interface" repeat the standard runs bit for
//    bit;
//  - ConservesMomentumAndEnergy: on the two-lattice slab (ideal gases 900 and 901 in pressure
//    equilibrium, random velocities, artificial viscosity on), the summed pair forces vanish and
//    sum_i m_i (v_i . a_i + du_i/dt) = 0, both to round-off (< 1e-13 of the sums of the terms'
//    magnitudes: ~100 terms per particle of relative error 1e-16); evolved by run_scene, linear
//    momentum to < 1e-13 of sum m|v| (as tests/validation/hydro_conservation.cpp) and total
//    energy to the leapfrog's level: the drift falls as dt^2 (halving dt_max divides it by more
//    than 3) and stays within twice the standard scheme's on the same run;
//  - Reproducible: on that slab, 1 and 2 OpenMP threads give bit-identical snapshots, and a run
//    stopped at a checkpoint and resumed repeats the uninterrupted one bit for bit (the sweeps
//    start from the density field, which checkpoints hold), as
//    tests/validation/hydro_reproducibility.cpp checks for the standard estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "sph/core/sfc.hpp"
#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/forces.hpp"
#include "sph/scene/scene.hpp"
#include "support/reproducible_run.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

constexpr double kLx = 4.0, kLy = 2.0;
constexpr int kCellsA = 14, kCellsB = 10;  // across kLy
constexpr double kRatio = 2.744;           // (kCellsA / kCellsB)^3
constexpr double kRhoB = 1.0;
constexpr double kEta = 1.487;

tree::Boundary slab_boundary() {
  return tree::Boundary::periodic_box({0, 0, 0}, {kLx, kLy, kLy});
}

/// A slab (see the top). `one_lattice`: spacing 2/kCellsA everywhere and m_A = kRatio m_B;
/// else equal masses on two lattices. u puts both in pressure equilibrium at P = 1 for ideal
/// gases with gamma 1.4; velocities uniform in [-v, v] per component (seeded). The exact
/// density is stored in the density field.
Particles make_slab(std::int64_t mat_a, std::int64_t mat_b, bool one_lattice, double v = 0,
                    unsigned seed = 1) {
  Particles p;
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::density, Field::material_id, Field::particle_id})
    p.require(f);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-v, v);
  std::int64_t id = 1;
  for (int side = 0; side < 2; ++side) {
    const bool a = side == 0;
    const int n = (a || one_lattice) ? kCellsA : kCellsB;
    const double d = kLy / n;
    const double rho = a ? kRatio * kRhoB : kRhoB;
    const int nx = static_cast<int>(std::lround(2.0 / d));
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < n; ++iy)
        for (int iz = 0; iz < n; ++iz) {
          const std::size_t i = p.size();
          p.resize(i + 1);
          p.vec(Field::position).x[i] = (a ? 0.0 : 2.0) + (ix + 0.5) * d;
          p.vec(Field::position).y[i] = (iy + 0.5) * d;
          p.vec(Field::position).z[i] = (iz + 0.5) * d;
          for (int c = 0; c < 3; ++c) p.vec(Field::velocity)[c][i] = uni(rng);
          p.real(Field::mass)[i] = rho * d * d * d;
          p.real(Field::smoothing_length)[i] = kEta * d;
          p.real(Field::density)[i] = rho;
          p.real(Field::internal_energy)[i] = 1.0 / (0.4 * rho);
          p.integer(Field::material_id)[i] = a ? mat_a : mat_b;
          p.integer(Field::particle_id)[i] = id++;
        }
  }
  return p;
}

scene::HydroConfig hydro(scene::DensityEstimate e) {
  scene::HydroConfig c;
  c.kernel = kernels::KernelType::wendland_c2;
  c.eta = kEta;
  c.density_estimate = e;
  return c;
}

physics::DensityStats density(Particles& p, tree::NeighbourSearch& s, scene::DensityEstimate e) {
  for (Field f :
       {Field::grad_h, Field::velocity_divergence, Field::velocity_curl, Field::neighbour_count})
    p.require(f);
  return physics::compute_density(p, s, hydro(e), 3);
}

// Ideal gas, gamma 1.4, for the force tests (the same for both materials: only the density and
// the pair forms differ between the estimates).
void ideal_gas_eos(Particles& p) {
  p.require(Field::pressure);
  p.require(Field::sound_speed);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = p.real(Field::density)[i], u = p.real(Field::internal_energy)[i];
    p.real(Field::pressure)[i] = 0.4 * rho * u;
    p.real(Field::sound_speed)[i] = std::sqrt(1.4 * 0.4 * u);
  }
}

/// Brute force over all pairs (minimum image), with each particle's h: the partition of unity
/// with the exact volumes, sum_j (m_j / rho_exact_j) W_ij - 1, the foreign volume fraction F_i
/// and the interface estimate's fixed point by Jacobi iteration to 1e-12.
struct Reference {
  std::vector<double> pu, foreign, rho;
};
Reference brute_force(const Particles& p, std::span<const double> rho_exact) {
  const auto x = p.vec(Field::position);
  const auto h = p.real(Field::smoothing_length);
  const auto m = p.real(Field::mass);
  const auto mat = p.integer(Field::material_id);
  const tree::Boundary b = slab_boundary();
  const double gam = kernels::kernel_gamma(kernels::KernelType::wendland_c2, 3);
  const std::size_t n = p.size();
  struct Pair {
    std::uint32_t j;
    double w;
  };
  std::vector<std::vector<Pair>> ngb(n);
  Reference r{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  std::vector<double> same(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double H = gam * h[i];
    double pu = 0, fv = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = b.min_image(x.x[i] - x.x[j], 0), dy = b.min_image(x.y[i] - x.y[j], 1),
                   dz = b.min_image(x.z[i] - x.z[j], 2);
      const double q = std::sqrt(dx * dx + dy * dy + dz * dz) / H;
      if (q >= 1) continue;
      const double W = 21.0 / (2 * M_PI * H * H * H) * std::pow(1 - q, 4) * (1 + 4 * q);
      pu += m[j] / rho_exact[j] * W;
      if (mat[j] == mat[i]) {
        same[i] += m[j] * W;
      } else {
        fv += m[j] / rho_exact[j] * W;
        ngb[i].push_back({static_cast<std::uint32_t>(j), m[j] * W});
      }
    }
    r.pu[i] = pu - 1;
    r.foreign[i] = fv;
    r.rho[i] = same[i] + fv * rho_exact[i];  // any start converges; this one is close
  }
  for (int it = 0; it < 200; ++it) {
    std::vector<double> next(n);
    double change = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double F = 0;
      for (const Pair& q : ngb[i]) F += q.w / r.rho[q.j];
      next[i] = same[i] / (1 - F);
      change = std::max(change, std::abs(next[i] / r.rho[i] - 1));
    }
    r.rho.swap(next);
    if (change < 1e-12) break;
  }
  return r;
}

TEST(HydroInterface, PlanarJumpDensity) {
  for (bool one_lattice : {true, false}) {
    Particles p = make_slab(100, 101, one_lattice);  // iron, granite: only the IDs matter here
    sort_by_morton(p);
    const std::vector<double> exact(p.real(Field::density).begin(), p.real(Field::density).end());
    std::map<std::string, double> worst;
    std::vector<double> rho_if;
    for (auto e : {scene::DensityEstimate::standard, scene::DensityEstimate::interface}) {
      tree::NeighbourSearch search(slab_boundary());
      const physics::DensityStats st = density(p, search, e);
      const auto rho = std::as_const(p).real(Field::density);
      double w = 0;
      for (std::size_t i = 0; i < p.size(); ++i) w = std::max(w, std::abs(rho[i] / exact[i] - 1));
      worst[scene::density_estimate_name(e)] = w;
      if (e == scene::DensityEstimate::interface) {
        rho_if.assign(rho.begin(), rho.end());
        std::printf("%s: %zu interface particles, %zu sweeps, last change %.1e, %zu floored\n",
                    one_lattice ? "one lattice" : "two lattices", st.interface_particles,
                    st.interface_sweeps, st.interface_change, st.interface_floored);
      }
      std::printf("  %-9s estimate: worst |rho/rho_exact - 1| = %.4f\n",
                  scene::density_estimate_name(e), w);
    }
    // The h of both runs is the standard estimate's: the same, so the reference uses it.
    const Reference ref = brute_force(p, exact);
    // Per lattice plane near the jump at x = 2: mean errors and the partition-of-unity residual.
    const auto x = std::as_const(p).vec(Field::position);
    std::map<long, std::tuple<double, double, double, int>> plane;
    double fixed_point = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      fixed_point = std::max(fixed_point, std::abs(rho_if[i] / ref.rho[i] - 1));
      const long key = std::lround(x.x[i] * 1e4);
      auto& [e, pu, f, cnt] = plane[key];
      e += rho_if[i] / exact[i] - 1;
      pu += ref.pu[i] / (1 - ref.foreign[i]);
      f += ref.foreign[i];
      ++cnt;
    }
    // The a-priori bound: linearised, e_i = (delta_i - sum_foreign V_j W_ij e_j) / (1 - F_i) with
    // delta_i the partition-of-unity residual, so max|e| <= max|delta/(1-F)| / (1 - kappa),
    // kappa = max F/(1-F) (< 1).
    double res = 0, kappa = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      res = std::max(res, std::abs(ref.pu[i]) / (1 - ref.foreign[i]));
      kappa = std::max(kappa, ref.foreign[i] / (1 - ref.foreign[i]));
    }
    const double bound = res / (1 - kappa);
    std::printf("  x: interface mean error %%, (PU - 1)/(1 - F) %%, F\n");
    for (const auto& [key, v] : plane) {
      const double xp = static_cast<double>(key) * 1e-4;
      const auto& [e, pu, f, cnt] = v;
      if (xp > 1.5 && xp < 2.5)
        std::printf("  %.3f: %+.3f %+.3f %.3f\n", xp, 100 * e / cnt, 100 * pu / cnt, f / cnt);
    }
    std::printf(
        "  library vs brute-force fixed point: %.2e; bound max|delta/(1-F)| / (1 - kappa) "
        "= %.4f / (1 - %.3f) = %.4f\n",
        fixed_point, res, kappa, bound);
    EXPECT_LT(fixed_point, 1e-5);
    EXPECT_GT(worst["standard"], 0.10);
    EXPECT_LT(kappa, 0.5);
    EXPECT_LT(worst["interface"], bound);
    EXPECT_LT(bound, one_lattice ? 0.02 : 0.05);
  }
}

void expect_same(std::span<const double> a, std::span<const double> b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << what;
}

TEST(HydroInterface, SingleMaterialUnchanged) {
  // Density, grad-h terms and forces on the slab with one material.
  Particles s = make_slab(900, 900, false, 0.1, 3), f = s;
  for (Particles* p : {&s, &f}) sort_by_morton(*p);
  tree::NeighbourSearch search_s(slab_boundary()), search_f(slab_boundary());
  density(s, search_s, scene::DensityEstimate::standard);
  const physics::DensityStats st = density(f, search_f, scene::DensityEstimate::interface);
  EXPECT_EQ(st.interface_particles, 0u);
  scene::ArtificialViscosityConfig av;
  for (auto [p, search, e] : {std::tuple{&s, &search_s, scene::DensityEstimate::standard},
                              std::tuple{&f, &search_f, scene::DensityEstimate::interface}}) {
    ideal_gas_eos(*p);
    const scene::HydroConfig hc = hydro(e);
    physics::ForceConfig fc;
    fc.hydro = &hc;
    fc.viscosity = &av;
    physics::compute_hydro_forces(*p, *search, fc);
  }
  const Particles &cs = s, &cf = f;
  for (Field fld : {Field::density, Field::grad_h, Field::internal_energy_rate})
    expect_same(cs.real(fld), cf.real(fld), "slab field");
  for (int c = 0; c < 3; ++c)
    expect_same(cs.vec(Field::acceleration)[c], cf.vec(Field::acceleration)[c], "acceleration");

  // Whole runs: the 3D Sod tube and the Sedov blast, standard and interface.
  struct Case {
    const char* name;
    io::Snapshot ic;
    std::string scene;
  };
  // The scenes of tests/validation/hydro_sod_3d.cpp and hydro_sedov.cpp (cruder), at most 25
  // steps each.
  icgen::SodSpec sod;
  sod.dimension = 3;
  sod.resolution = 8;
  sod.gamma = 5.0 / 3.0;
  icgen::SedovSpec sed;
  sed.n_side = 16;
  const char* common =
      "dimension = 3\ncheckpoint_every = 0\nmax_steps = 25\n[hydro]\nkernel = "
      "\"cubic_spline\"\neta = 1.2348\ncfl = 0.2\n[artificial_viscosity]\nalpha = 1.0\nbeta = "
      "2.0\nbalsara = true\n[materials.0]\ngamma = 1.6666666666666667\n";
  const std::vector<Case> cases{
      {"sod3d", icgen::make_sod(sod),
       std::string("[run]\nt_end = 0.2\n") + common +
           "[box]\nperiodic = [2.0, 0.5, 0.5]\n[artificial_conductivity]\nalpha_u = 1.0\n"},
      {"sedov", icgen::make_sedov(sed),
       std::string("[run]\nt_end = 0.1\n") + common + "[box]\nperiodic = [1.0, 1.0, 1.0]\n"},
  };
  for (const Case& c : cases) {
    io::Snapshot out[2];
    long steps[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      test::TempDir dir;
      scene::Scene sc = scene::parse_scene(
          c.scene, c.name, dir.path().string(),
          {std::string("hydro.density_estimate=") + (k ? "interface" : "standard")});
      sc.run.output_dir = dir.file("out");
      integrator::RunOptions ro;
      ro.progress = false;
      steps[k] = integrator::run_scene(sc, c.ic, ro).steps;
      out[k] = icgen::last_snapshot(sc.run.output_dir);
    }
    std::printf("%s: %ld steps each\n", c.name, steps[0]);
    EXPECT_GE(steps[0], 20);  // to t_end or 25 steps
    EXPECT_EQ(steps[0], steps[1]);
    const Particles &a = out[0].particles, &b = out[1].particles;
    for (Field fld : {Field::density, Field::internal_energy, Field::smoothing_length})
      expect_same(a.real(fld), b.real(fld), c.name);
    for (Field fld : {Field::position, Field::velocity})
      for (int d = 0; d < 3; ++d) expect_same(a.vec(fld)[d], b.vec(fld)[d], c.name);
  }
}

struct Sums {
  double momentum[3] = {0, 0, 0}, momentum_scale = 0, power = 0, power_scale = 0;
};

Sums force_sums(const Particles& p) {
  Sums s;
  const auto m = p.real(Field::mass);
  const auto v = p.vec(Field::velocity);
  const auto a = p.vec(Field::acceleration);
  const auto du = p.real(Field::internal_energy_rate);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double va = 0, aa = 0, vv = 0;
    for (int c = 0; c < 3; ++c) {
      s.momentum[c] += m[i] * a[c][i];
      va += v[c][i] * a[c][i];
      aa += a[c][i] * a[c][i];
      vv += v[c][i] * v[c][i];
    }
    s.momentum_scale += m[i] * std::sqrt(aa);
    s.power += m[i] * (va + du[i]);
    s.power_scale += m[i] * (std::sqrt(vv * aa) + std::abs(du[i]));
  }
  return s;
}

const char* kSlabScene = R"([run]
t_end = 0.1
dimension = 3
checkpoint_every = 0
[box]
periodic = [4.0, 2.0, 2.0]
[hydro]
kernel = "wendland_c2"
eta = 1.487
[artificial_viscosity]
alpha = 1.0
beta = 2.0
[materials.900]
eos = "ideal_gas"
gamma = 1.4
[materials.901]
eos = "ideal_gas"
gamma = 1.4
)";

TEST(HydroInterface, ConservesMomentumAndEnergy) {
  // The semi-discrete sums, once, on the slab with random velocities (10% of the sound speed).
  for (auto e : {scene::DensityEstimate::standard, scene::DensityEstimate::interface}) {
    Particles p = make_slab(900, 901, false, 0.1, 5);
    sort_by_morton(p);
    tree::NeighbourSearch search(slab_boundary());
    density(p, search, e);
    ideal_gas_eos(p);
    const scene::HydroConfig hc = hydro(e);
    scene::ArtificialViscosityConfig av;
    physics::ForceConfig fc;
    fc.hydro = &hc;
    fc.viscosity = &av;
    physics::compute_hydro_forces(p, search, fc);
    const Sums s = force_sums(p);
    const double dp = std::sqrt(s.momentum[0] * s.momentum[0] + s.momentum[1] * s.momentum[1] +
                                s.momentum[2] * s.momentum[2]) /
                      s.momentum_scale;
    const double de = std::abs(s.power) / s.power_scale;
    std::printf(
        "%s: |sum m a| / sum m|a| = %.2e, |sum m (v.a + du/dt)| / sum m (|v||a| + "
        "|du/dt|) = %.2e\n",
        scene::density_estimate_name(e), dp, de);
    EXPECT_LT(dp, 1e-13);
    EXPECT_LT(de, 1e-13);
  }
  // Evolved: momentum to round-off, energy to the leapfrog's dt^2.
  std::map<std::string, double> drift;
  for (const char* e : {"standard", "interface"})
    for (double dt : {0.004, 0.002}) {
      test::TempDir dir;
      scene::Scene sc = scene::parse_scene(
          kSlabScene, "slab.toml", dir.path().string(),
          {std::string("hydro.density_estimate=") + e, "run.dt_max=" + std::to_string(dt)});
      sc.run.output_dir = dir.file("out");
      io::Snapshot ic;
      ic.particles = make_slab(900, 901, false, 0.1, 5);
      ic.header.box_size = {kLx, kLy, kLy};
      ic.header.dimension = 3;
      integrator::RunOptions ro;
      ro.progress = false;
      const integrator::RunSummary r = integrator::run_scene(sc, ic, ro);
      // The largest error over every step's diagnostics row, not the end against the start.
      const double energy = test::run_energy_error(sc.run.output_dir);
      std::printf(
          "%s, dt_max %.3f: %ld steps, energy error %.3e (max over steps; end %.3e), "
          "momentum drift %.2e\n",
          e, dt, r.steps, energy, r.energy_drift, r.momentum_drift);
      EXPECT_LT(r.momentum_drift, 1e-13);
      drift[std::string(e) + std::to_string(dt)] = energy;
    }
  const double i1 = drift["interface" + std::to_string(0.004)];
  const double i2 = drift["interface" + std::to_string(0.002)];
  const double s1 = drift["standard" + std::to_string(0.004)];
  EXPECT_GT(i1 / i2, 3.0);
  EXPECT_LT(i1, 2 * s1);
}

TEST(HydroInterface, Reproducible) {
  test::TempDir dir;
  auto scene_in = [&](const std::string& out) {
    scene::Scene sc = scene::parse_scene(kSlabScene, "slab.toml", dir.path().string(),
                                         {"hydro.density_estimate=interface", "run.t_end=0.05",
                                          "run.dt_max=0.004", "run.snapshot_every=0.025"});
    sc.run.output_dir = dir.file(out);
    return sc;
  };
  io::Snapshot ic;
  ic.particles = make_slab(900, 901, false, 0.1, 9);
  ic.header.box_size = {kLx, kLy, kLy};
  ic.header.dimension = 3;
  test::expect_thread_and_resume_reproducible(scene_in, ic);
}

}  // namespace
