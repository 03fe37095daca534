// Planet, disk and escaping matter (sph/analysis/disk.hpp) on set-ups whose answer is known
// exactly, G = 1: a cold uniform sphere (M = 1, R = 1, every density exactly 3 / (4 pi), so
// its SPH volume is that of the sphere and R_p = 1) with test particles of 1e-9 of its mass
// placed on Keplerian orbits of chosen periapsis q and eccentricity e:
//   q = 1.5 (e = 0, 0.3, 0.8)      -> disk; a_eq = q (1 + e) = 1.5, 1.95, 2.7;
//   q = 0.5 (e = 0.6), at apoapsis -> planet (falls back);
//   e = 1.5 (hyperbolic)           -> escaping.
// The test particles move M_p by 1e-9 of the classification margins, so counts are exact and
// the sums agree with the closed forms to 1e-6 relative (the planet's own mass in mu is
// 1 + 1e-9 n_fall; the falling particles inside 2 R_p add ~1e-9 to R_p). The sphere is built
// of mirror pairs so that its centre of mass is the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "sph/analysis/disk.hpp"
#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"

namespace {

using namespace sph;
constexpr double pi = constants::pi;
const double rho0 = 3.0 / (4.0 * pi);  // M = 1, R = 1
constexpr double m_test = 1e-9;

Particles empty_store() {
  Particles p;
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::density, Field::material_id, Field::particle_id})
    p.require(f);
  return p;
}

std::size_t add(Particles& p, std::array<double, 3> x, std::array<double, 3> v, double m,
                double rho, double h, std::int64_t material) {
  const std::size_t i = p.size();
  p.resize(i + 1);
  for (std::size_t c = 0; c < 3; ++c) {
    p.vec(Field::position)[static_cast<int>(c)][i] = x[c];
    p.vec(Field::velocity)[static_cast<int>(c)][i] = v[c];
  }
  p.real(Field::mass)[i] = m;
  p.real(Field::density)[i] = rho;
  p.real(Field::smoothing_length)[i] = h;
  p.integer(Field::material_id)[i] = material;
  p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
  return i;
}

// n particles in mirror pairs about c, so that their centre of mass is c to rounding.
void add_sphere(Particles& p, std::size_t n, double M, double R, std::array<double, 3> c,
                std::array<double, 3> v, std::int64_t material, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = 1.5 * R * std::cbrt(4.18879 / static_cast<double>(n));
  const double rho = M / (4.0 / 3.0 * pi * R * R * R);
  for (std::size_t k = 0; k < n / 2; ++k) {
    double x, y, z;
    do {
      x = u(rng), y = u(rng), z = u(rng);
    } while (x * x + y * y + z * z > 1);
    for (double s : {1.0, -1.0})
      add(p, {c[0] + s * R * x, c[1] + s * R * y, c[2] + s * R * z}, v,
          M / static_cast<double>(n), rho, h, material);
  }
}

// A test particle on the orbit (q, e) about the origin in the xy-plane at true anomaly nu,
// mu = G (M + m).
std::size_t add_orbit(Particles& p, double q, double e, double nu, double mu) {
  const double semi_latus = q * (1 + e);
  const double r = semi_latus / (1 + e * std::cos(nu));
  const double vr = std::sqrt(mu / semi_latus) * e * std::sin(nu);
  const double vt = std::sqrt(mu / semi_latus) * (1 + e * std::cos(nu));
  const double c = std::cos(nu), s = std::sin(nu);
  return add(p, {r * c, r * s, 0}, {vr * c - vt * s, vr * s + vt * c, 0}, m_test, rho0, 0.1,
             100);
}

struct Expected {
  std::size_t disk = 0, fall = 0, escaping = 0;
  double L_disk = 0, beyond_roche = 0;
};

Particles planet_with_orbits(Expected& ex) {
  Particles p = empty_store();
  add_sphere(p, 4000, 1.0, 1.0, {0, 0, 0}, {0, 0, 0}, 101, 7);
  const double mu = 1.0 + m_test;  // the planet's mass in mu, plus the particle's
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> anomaly(0, 2 * pi);
  for (int k = 0; k < 30; ++k)
    for (double e : {0.0, 0.3, 0.8}) {
      add_orbit(p, 1.5, e, anomaly(rng), mu);
      ++ex.disk;
      ex.L_disk += m_test * std::sqrt(mu * 1.5 * (1 + e));
      if (1.5 * (1 + e) > 2.456) ex.beyond_roche += m_test;  // a_R for rho_s = rho_p
    }
  for (int k = 0; k < 20; ++k) {
    add_orbit(p, 0.5, 0.6, pi, mu);  // apoapsis r = 2: outside R_p, falls back
    ++ex.fall;
  }
  for (int k = 0; k < 20; ++k) {
    add_orbit(p, 2.0, 1.5, 0.5 + 0.01 * k, mu);
    ++ex.escaping;
  }
  return p;
}

analysis::DiskOptions unit_options() {
  analysis::DiskOptions o;
  o.remnant.G = 1.0;
  o.satellite_density = rho0;  // a_R = 2.456 R_p
  return o;
}

TEST(Disk, TestParticlesOnKnownOrbitsAreClassifiedByPeriapsis) {
  Expected ex;
  const Particles p = planet_with_orbits(ex);
  const auto r = analysis::find_disk(p, unit_options());
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.planet.n_particles, 4000 + ex.fall);
  EXPECT_EQ(r.disk.n_particles, ex.disk);
  EXPECT_EQ(r.escaping.n_particles, ex.escaping);
  EXPECT_NEAR(r.planet_radius, 1.0, 1e-8);  // + the falling particles' volume, ~1e-9
  EXPECT_NEAR(r.mass_within_planet_radius, 1.0, 1e-12);
  EXPECT_NEAR(r.planet.mass, 1.0 + m_test * static_cast<double>(ex.fall), 1e-12);
  EXPECT_NEAR(r.disk.mass, m_test * static_cast<double>(ex.disk), 1e-18);
  EXPECT_NEAR(r.roche_radius, 2.456, 2.456 * 1e-8);
  EXPECT_NEAR(r.disk_mass_beyond_roche, ex.beyond_roche, 1e-20);
  // L_disk along +z (prograde orbits in the xy-plane), about the planet's centre.
  const auto& L = *r.disk.angular_momentum;
  EXPECT_NEAR(L[2], ex.L_disk, ex.L_disk * 1e-6);
  EXPECT_NEAR(std::hypot(L[0], L[1]), 0.0, ex.L_disk * 1e-9);
  // Ida et al. 1997 with M_esc = 0.
  const double Ms = 1.9 * L[2] / std::sqrt(r.planet.mass * r.roche_radius) - 1.1 * r.disk.mass;
  EXPECT_NEAR(r.predicted_satellite_mass, Ms, std::abs(Ms) * 1e-6);
  EXPECT_GT(r.predicted_satellite_mass, 0.0);
  // Every particle has its class; the planet's rows carry the planet's material.
  EXPECT_NEAR(r.planet.material_mass.at(101), 1.0, 1e-12);
  EXPECT_EQ(r.disk.material_mass.count(101), 0u);
}

// A companion (M = 0.3, R = 0.5) is classified as one body on its orbit about the planet:
// circular at d = 6 -> disk; receding at 1.5 times the pair's escape speed -> escaping; on an
// orbit with periapsis 0.5 -> planet, which then counts its mass, while the mass within R_p
// stays the sphere's (the merger is not over).
TEST(Disk, ACompanionIsClassifiedByItsOwnOrbit) {
  const double M1 = 1, M2 = 0.3, d = 6, mu = M1 + M2;
  auto make = [&](double vx, double vy) {
    Particles p = empty_store();
    add_sphere(p, 4000, M1, 1.0, {0, 0, 0}, {-vx * M2 / mu, -vy * M2 / mu, 0}, 101, 7);
    add_sphere(p, 1000, M2, 0.5, {d, 0, 0}, {vx * M1 / mu, vy * M1 / mu, 0}, 100, 8);
    return p;
  };
  const double v_circ = std::sqrt(mu / d), v_esc = std::sqrt(2 * mu / d);
  // Periapsis 0.5 from apoapsis d: e = (d - q)/(d + q), v_apo = sqrt(mu (1 - e) / d).
  const double e = (d - 0.5) / (d + 0.5), v_apo = std::sqrt(mu * (1 - e) / d);
  const auto o = unit_options();
  const auto disk = analysis::find_disk(make(0, v_circ), o);
  EXPECT_EQ(disk.planet.n_particles, 4000u);
  EXPECT_EQ(disk.disk.n_particles, 1000u);
  EXPECT_NEAR(disk.disk.mass, M2, 1e-12);
  const auto esc = analysis::find_disk(make(1.5 * v_esc, 0), o);
  EXPECT_EQ(esc.planet.n_particles, 4000u);
  EXPECT_EQ(esc.escaping.n_particles, 1000u);
  const auto fall = analysis::find_disk(make(0, v_apo), o);
  EXPECT_EQ(fall.planet.n_particles, 5000u);
  EXPECT_NEAR(fall.planet.mass, M1 + M2, 1e-12);
  EXPECT_NEAR(fall.mass_within_planet_radius, M1, 1e-12);
  EXPECT_NEAR(fall.planet_radius, 1.0, 1e-12);
  EXPECT_LT(fall.mass_within_planet_radius / fall.planet.mass, 0.8);
}

TEST(Disk, BadInputIsNamed) {
  Expected ex;
  Particles p = planet_with_orbits(ex);
  auto o = unit_options();
  o.satellite_density = 0;
  EXPECT_THROW(
      {
        try {
          analysis::find_disk(p, o);
        } catch (const InputError& err) {
          EXPECT_NE(std::string(err.what()).find("--satellite-density"), std::string::npos);
          throw;
        }
      },
      InputError);
  p.real(Field::density)[17] = -1;
  EXPECT_THROW(
      {
        try {
          analysis::find_disk(p, unit_options());
        } catch (const InputError& err) {
          EXPECT_NE(std::string(err.what()).find("Densities"), std::string::npos);
          EXPECT_NE(std::string(err.what()).find("particle 17"), std::string::npos);
          throw;
        }
      },
      InputError);
}

}  // namespace
