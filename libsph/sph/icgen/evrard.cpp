#include "sph/icgen/evrard.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/icgen/lattice.hpp"

namespace sph::icgen {
namespace {

std::size_t count_in_sphere(std::size_t n_side) {
  const double a = 2.0 / static_cast<double>(n_side);
  const LatticeSpec ls{{-1, -1, -1}, {n_side, n_side, n_side}, a};
  std::size_t n = 0;
  for (const auto& q : fcc_lattice(ls))
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] <= 1.0) ++n;
  return n;
}

}  // namespace

EvrardSpec evrard_spec_for_particles(std::size_t total) {
  if (total == 0) throw InputError("evrard", "--particles must be > 0");
  // About (4 pi / 3) / (2/n)^3 * 4 = (2 pi / 3) n^3 lattice points fall in the unit sphere.
  const double guess = std::cbrt(static_cast<double>(total) * 3.0 / (2.0 * std::numbers::pi));
  EvrardSpec best;
  std::size_t best_diff = SIZE_MAX;
  const auto lo = static_cast<std::size_t>(std::max(2.0, std::floor(guess) - 1));
  for (std::size_t n = lo; n <= lo + 3; ++n) {
    const std::size_t c = count_in_sphere(n);
    const std::size_t diff = c > total ? c - total : total - c;
    if (diff < best_diff) {
      best_diff = diff;
      best.n_side = n;
    }
  }
  return best;
}

io::Snapshot make_evrard(const EvrardSpec& s) {
  if (s.n_side < 2) throw InputError("evrard", "n_side must be >= 2");
  if (!(s.mass > 0) || !(s.radius > 0) || !(s.u >= 0) || !(s.eta > 0))
    throw InputError("evrard", "mass, radius and eta must be > 0 and u >= 0");
  const double a = 2.0 / static_cast<double>(s.n_side);
  const LatticeSpec ls{{-1, -1, -1}, {s.n_side, s.n_side, s.n_side}, a};
  std::vector<std::array<double, 3>> pts;
  for (const auto& q : fcc_lattice(ls)) {
    const double r0 = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (r0 > 1.0 || r0 == 0.0) continue;
    // r = R r0^(3/2): the enclosed fraction r0^3 becomes (r/R)^2.
    const double f = s.radius * std::sqrt(r0);
    pts.push_back({f * q[0], f * q[1], f * q[2]});
  }
  const std::size_t n = pts.size();
  Particles p(n);
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::particle_id, Field::material_id})
    p.require(f);
  auto x = p.vec(Field::position);
  auto mass = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  auto u = p.real(Field::internal_energy);
  auto id = p.integer(Field::particle_id);
  const double m = s.mass / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    x.x[i] = pts[i][0];
    x.y[i] = pts[i][1];
    x.z[i] = pts[i][2];
    const double r = std::sqrt(pts[i][0] * pts[i][0] + pts[i][1] * pts[i][1] + pts[i][2] * pts[i][2]);
    const double rho = s.mass / (2.0 * std::numbers::pi * s.radius * s.radius * r);
    mass[i] = m;
    h[i] = s.eta * std::cbrt(m / rho);
    u[i] = s.u;
    id[i] = static_cast<std::int64_t>(i + 1);
  }
  io::Snapshot snap;
  snap.particles = std::move(p);
  snap.header.box_size = {2 * s.radius, 2 * s.radius, 2 * s.radius};
  snap.header.periodic = false;
  snap.header.dimension = 3;
  snap.parameters = {{"icgen:problem", "evrard"}, {"icgen:lattice", "fcc"},
                     {"icgen:n_side", std::to_string(s.n_side)}};
  return snap;
}

double evrard_potential_energy(const EvrardSpec& s, double G) {
  return -2.0 / 3.0 * G * s.mass * s.mass / s.radius;
}

}  // namespace sph::icgen
