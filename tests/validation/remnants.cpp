// Bound remnants (sph/analysis/remnants.hpp) on set-ups with known answers, G = 1:
// two cold uniform spheres (mass M, radius R, centres d apart) receding at v_rel:
//   mutual escape speed v_esc = sqrt(2 G (M_1 + M_2) / d)  (two-body energy zero);
// at 1.5 v_esc they are two remnants with their own masses, at 0.9 v_esc one (merged as a
// bound pair; per particle the lighter sphere escapes the larger, v^2/2 > G M_1 / d, since
// 0.9^2 > M_1/(M_1 + M_2) = 2/3), at 0.5 v_esc one even without merging. Masses are compared exactly (the member
// sets must be the spheres' particles); the order test to 1e-12 relative (sums reordered).
// Each method of the members' potential (direct, tree, monopole) gives the same remnants.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "sph/analysis/clumps.hpp"
#include "sph/analysis/remnants.hpp"
#include "sph/core/error.hpp"

namespace {

using namespace sph;

void add_sphere(Particles& p, std::size_t n, double M, double R, std::array<double, 3> c,
                std::array<double, 3> v, std::int64_t material, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const std::size_t start = p.size();
  p.resize(start + n);
  const double h = 1.5 * R * std::cbrt(4.18879 / static_cast<double>(n));  // ~1.5 spacings
  for (std::size_t k = start; k < start + n; ++k) {
    double x, y, z;
    do {
      x = u(rng);
      y = u(rng);
      z = u(rng);
    } while (x * x + y * y + z * z > 1);
    p.vec(Field::position).x[k] = c[0] + R * x;
    p.vec(Field::position).y[k] = c[1] + R * y;
    p.vec(Field::position).z[k] = c[2] + R * z;
    for (int d = 0; d < 3; ++d) p.vec(Field::velocity)[d][k] = v[static_cast<std::size_t>(d)];
    p.real(Field::mass)[k] = M / static_cast<double>(n);
    p.real(Field::smoothing_length)[k] = h;
    p.integer(Field::material_id)[k] = material;
    p.integer(Field::particle_id)[k] = static_cast<std::int64_t>(k + 1);
  }
}

Particles empty_store() {
  Particles p;
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::material_id, Field::particle_id})
    p.require(f);
  return p;
}

/// Sphere 1 (M = 1, 2000 particles) at the origin, sphere 2 (M = 0.5, 1000) at x = d = 8,
/// receding along x at `factor` v_esc (momentum-balanced).
Particles two_spheres(double factor) {
  std::mt19937_64 rng(3);
  const double M1 = 1, M2 = 0.5, d = 8;
  const double vrel = factor * std::sqrt(2 * (M1 + M2) / d);
  Particles p = empty_store();
  add_sphere(p, 2000, M1, 1.0, {0, 0, 0}, {-vrel * M2 / (M1 + M2), 0, 0}, 101, rng);
  add_sphere(p, 1000, M2, 0.8, {d, 0, 0}, {vrel * M1 / (M1 + M2), 0, 0}, 100, rng);
  return p;
}

analysis::RemnantOptions unit_g() {
  analysis::RemnantOptions o;
  o.G = 1.0;
  return o;
}

// Every potential method must give the same remnants on these set-ups.
constexpr analysis::PotentialMethod all_methods[] = {analysis::PotentialMethod::direct,
                                                     analysis::PotentialMethod::tree,
                                                     analysis::PotentialMethod::monopole};

TEST(Remnants, SpheresFasterThanMutualEscapeAreTwoRemnants) {
  for (auto [crit, method] :
       {std::pair{analysis::BoundCriterion::energy, analysis::PotentialMethod::direct},
        std::pair{analysis::BoundCriterion::energy, analysis::PotentialMethod::tree},
        std::pair{analysis::BoundCriterion::energy, analysis::PotentialMethod::monopole},
        std::pair{analysis::BoundCriterion::miluphcuda, analysis::PotentialMethod::direct}}) {
    auto o = unit_g();
    o.criterion = crit;
    o.potential = method;
    const auto r = analysis::find_remnants(two_spheres(1.5), o);
    ASSERT_EQ(r.table.groups.size(), 2u);
    EXPECT_TRUE(r.converged);
    EXPECT_EQ(r.table.groups[0].n_particles, 2000u);
    EXPECT_EQ(r.table.groups[1].n_particles, 1000u);
    EXPECT_NEAR(r.table.groups[0].mass, 1.0, 1e-12);
    EXPECT_NEAR(r.table.groups[1].mass, 0.5, 1e-12);
    EXPECT_NEAR(r.table.groups[0].material_mass.at(101), 1.0, 1e-12);
    EXPECT_EQ(r.table.groups[1].material_mass.count(101), 0u);
    EXPECT_NEAR(r.table.unbound_mass, 0.0, 1e-12);
    EXPECT_NEAR(r.table.groups[0].mass_fraction, 2.0 / 3.0, 1e-12);
  }
}

// The spheres at 1.5 v_esc again, now joined by a thin line of light particles (a debris
// bridge, 1e-6 of the mass) so that friends-of-friends makes them one clump. Seeded with the
// whole clump, each sphere binds its own particles and the pair passed for one remnant; seeded
// with the densest core it is two (masses to the bridge's 1e-6).
TEST(Remnants, BridgedSpheresFasterThanMutualEscapeAreTwoRemnants) {
  Particles p = two_spheres(1.5);
  const double M1 = 1, M2 = 0.5, d = 8, vrel = 1.5 * std::sqrt(2 * (M1 + M2) / d);
  const double h = p.real(Field::smoothing_length)[0];
  const std::size_t start = p.size();
  const double x0 = 0.9, x1 = d - 0.7, step = 0.5 * h;
  const auto nb = static_cast<std::size_t>((x1 - x0) / step) + 1;
  p.resize(start + nb);
  for (std::size_t k = 0; k < nb; ++k) {
    const std::size_t i = start + k;
    const double xk = x0 + step * static_cast<double>(k);
    p.vec(Field::position).x[i] = xk;
    p.vec(Field::position).y[i] = 0;
    p.vec(Field::position).z[i] = 0;
    // velocity interpolated between the spheres' (a stretched tail)
    const double f = xk / d;
    p.vec(Field::velocity).x[i] = -vrel * M2 / (M1 + M2) + f * vrel;
    p.vec(Field::velocity).y[i] = p.vec(Field::velocity).z[i] = 0;
    p.real(Field::mass)[i] = 1e-6 / static_cast<double>(nb);
    p.real(Field::smoothing_length)[i] = h;
    p.integer(Field::material_id)[i] = 101;
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
  }
  auto o = unit_g();
  ASSERT_EQ(analysis::find_clumps(p, o.link, 10).table.groups.size(), 1u);  // one clump
  for (auto method : all_methods) {
    o.potential = method;
    const auto r = analysis::find_remnants(p, o);
    ASSERT_EQ(r.table.groups.size(), 2u);
    EXPECT_NEAR(r.table.groups[0].mass, 1.0, 1e-6);
    EXPECT_NEAR(r.table.groups[1].mass, 0.5, 1e-6);
  }
}

TEST(Remnants, SpheresSlowerThanMutualEscapeAreOne) {
  for (auto method : all_methods) {
  auto o = unit_g();
  o.potential = method;
  auto r = analysis::find_remnants(two_spheres(0.9), o);
  ASSERT_EQ(r.table.groups.size(), 1u);  // bound pair, merged
  EXPECT_NEAR(r.table.groups[0].mass, 1.5, 1e-12);
  o.merge_bound = false;
  r = analysis::find_remnants(two_spheres(0.9), o);
  EXPECT_EQ(r.table.groups.size(), 2u);  // per particle each sphere escapes the other
  r = analysis::find_remnants(two_spheres(0.5), o);
  ASSERT_EQ(r.table.groups.size(), 1u);  // per particle bound to the larger sphere
  EXPECT_NEAR(r.table.groups[0].mass, 1.5, 1e-12);
  }
}

/// A cold sphere plus particles 10x faster than its escape speed, scattered around it.
Particles sphere_and_debris(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Particles p = empty_store();
  add_sphere(p, 3000, 1.0, 1.0, {0, 0, 0}, {0, 0, 0}, 101, rng);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g(0, 1);
  const std::size_t start = p.size();
  p.resize(start + 500);
  const double vesc = std::sqrt(2.0);
  for (std::size_t k = start; k < p.size(); ++k) {
    double dir[3] = {g(rng), g(rng), g(rng)};
    const double nrm = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    const double r = 1.2 + 5 * (u(rng) + 1);
    double vd[3] = {g(rng), g(rng), g(rng)};
    const double vn = std::sqrt(vd[0] * vd[0] + vd[1] * vd[1] + vd[2] * vd[2]);
    for (int d = 0; d < 3; ++d) {
      p.vec(Field::position)[d][k] = r * dir[d] / nrm;
      p.vec(Field::velocity)[d][k] = 10 * vesc * vd[d] / vn;
    }
    p.real(Field::mass)[k] = 1e-5;
    p.real(Field::smoothing_length)[k] = 0.5;
    p.integer(Field::material_id)[k] = 102;
    p.integer(Field::particle_id)[k] = static_cast<std::int64_t>(k + 1);
  }
  return p;
}

TEST(Remnants, BoundSphereWithFastDebrisHasTheSpheresMass) {
  for (auto method : all_methods) {
    auto o = unit_g();
    o.potential = method;
    const auto r = analysis::find_remnants(sphere_and_debris(4), o);
    ASSERT_GE(r.table.groups.size(), 1u);
    EXPECT_EQ(r.table.groups[0].n_particles, 3000u);
    EXPECT_NEAR(r.table.groups[0].mass, 1.0, 1e-12);
    EXPECT_NEAR(r.table.unbound_mass, 500 * 1e-5, 1e-12);
    EXPECT_NEAR(r.table.extra_totals.at(0).second, 500 * 1e-5, 1e-12);  // all escaping
    EXPECT_EQ(r.table.groups[0].material_mass.count(102), 0u);
  }
}

TEST(Remnants, SpinPeriodOfARigidRotator) {
  // Rigid rotation omega about z of a body symmetric under x, y, z -> -x, -y, -z (so that
  // the products of inertia vanish and z is a principal axis): L = I_z omega and the period
  // is 2 pi / omega, to rounding (1e-10 relative).
  std::mt19937_64 rng(9);
  Particles base = empty_store();
  add_sphere(base, 500, 1.0 / 8, 1.0, {0, 0, 0}, {0, 0, 0}, 101, rng);
  Particles p = empty_store();
  p.resize(8 * base.size());
  const double omega = 0.3;  // well below breakup sqrt(G M / R^3) = 1
  std::size_t k = 0;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1})
        for (std::size_t i = 0; i < base.size(); ++i, ++k) {
          const double x = sx * base.vec(Field::position).x[i];
          const double y = sy * base.vec(Field::position).y[i];
          p.vec(Field::position).x[k] = x;
          p.vec(Field::position).y[k] = y;
          p.vec(Field::position).z[k] = sz * base.vec(Field::position).z[i];
          p.vec(Field::velocity).x[k] = -omega * y;
          p.vec(Field::velocity).y[k] = omega * x;
          p.real(Field::mass)[k] = base.real(Field::mass)[i];
          p.real(Field::smoothing_length)[k] = base.real(Field::smoothing_length)[i];
          p.integer(Field::material_id)[k] = 101;
          p.integer(Field::particle_id)[k] = static_cast<std::int64_t>(k + 1);
        }
  const auto r = analysis::find_remnants(p, unit_g());
  ASSERT_EQ(r.table.groups.size(), 1u);
  const double expected = 2 * constants::pi / omega;
  EXPECT_NEAR(*r.table.groups[0].spin_period, expected, 1e-10 * expected);
  EXPECT_GT((*r.table.groups[0].angular_momentum)[2], 0.0);
}

TEST(Remnants, AutoChoosesTheTreeAboveTheDirectLimit) {
  auto o = unit_g();
  o.direct_limit = 100;
  EXPECT_EQ(analysis::find_remnants(two_spheres(1.5), o).method, analysis::PotentialMethod::tree);
  o.direct_limit = 100000;
  EXPECT_EQ(analysis::find_remnants(two_spheres(1.5), o).method,
            analysis::PotentialMethod::direct);
}

// The tree's potential at members and at massless non-member targets against the direct sum:
// RMS relative error below 1e-3 at theta = 0.5 (the accuracy tests/validation/gravity.cpp
// asserts for accelerations; the potential, one order lower in the multipole expansion's
// error, is more accurate), and smaller at theta = 0.3 than at 0.7.
TEST(RemnantPotential, TreeAgreesWithDirectSummation) {
  Particles p = two_spheres(1.5);
  Particles debris = sphere_and_debris(6);
  p.append(debris);
  const auto x = std::as_const(p).vec(Field::position);
  const auto m = std::as_const(p).real(Field::mass);
  std::vector<std::uint32_t> members(2000), targets;  // sphere 1; targets: every 3rd particle
  std::iota(members.begin(), members.end(), 0u);
  for (std::uint32_t i = 0; i < p.size(); i += 3) targets.push_back(i);
  std::vector<double> ref(targets.size()), got(targets.size());
  analysis::remnant_potential(x, m, members, targets, {0, 0, 0},
                              {analysis::PotentialMethod::direct, 1.0}, ref);
  auto rms = [&](double theta) {
    analysis::remnant_potential(x, m, members, targets, {0, 0, 0},
                                {analysis::PotentialMethod::tree, 1.0, theta}, got);
    double s = 0;
    for (std::size_t k = 0; k < ref.size(); ++k) s += std::pow((got[k] - ref[k]) / ref[k], 2);
    return std::sqrt(s / static_cast<double>(ref.size()));
  };
  const double e3 = rms(0.3), e5 = rms(0.5), e7 = rms(0.7);
  std::printf("potential RMS relative error: theta 0.3 %.2e, 0.5 %.2e, 0.7 %.2e\n", e3, e5, e7);
  EXPECT_LT(e5, 1e-3);
  EXPECT_LT(e3, e7);
}

TEST(Remnants, AnswerDoesNotDependOnParticleOrder) {
  Particles p = two_spheres(1.5);
  Particles debris = sphere_and_debris(5);
  p.append(debris);
  for (std::size_t k = 0; k < p.size(); ++k)
    p.integer(Field::particle_id)[k] = static_cast<std::int64_t>(k + 1);
  auto o = unit_g();
  o.potential = analysis::PotentialMethod::tree;  // the method whose sums depend on order
  const auto a = analysis::find_remnants(p, o);
  std::vector<std::size_t> perm(p.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(1));
  Particles q = p;
  q.permute(perm);
  const auto b = analysis::find_remnants(q, o);
  ASSERT_EQ(a.table.groups.size(), b.table.groups.size());
  for (std::size_t k = 0; k < a.table.groups.size(); ++k) {
    EXPECT_EQ(a.table.groups[k].n_particles, b.table.groups[k].n_particles);
    EXPECT_NEAR(a.table.groups[k].mass, b.table.groups[k].mass, 1e-12 * a.table.groups[k].mass);
  }
  for (std::size_t k = 0; k < q.size(); ++k) EXPECT_EQ(b.remnant_id[k], a.remnant_id[perm[k]]);
}

TEST(Remnants, BadGravitationalConstant) {
  auto o = unit_g();
  o.G = 0;
  EXPECT_THROW(analysis::find_remnants(two_spheres(1.0), o), InputError);
}

}  // namespace
