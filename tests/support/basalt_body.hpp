#pragma once
// Basalt particles for the solid-body tests (strength, fracture): Benz & Asphaug's (1999)
// basalt, SWIFT's Tillotson ID 103, at rest with u = 0 and the density the continuity
// estimate starts from (rho0 = 2700 kg/m^3: P = 0; below it, tension).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/io/snapshot.hpp"

namespace sph::test {

/// One particle per point, `number_density` points per unit volume (per length or area in
/// `dim` < 3), each of mass rho / number_density, density rho and h = eta n^(-1/dim).
inline io::Snapshot basalt_body(const std::vector<std::array<double, 3>>& points,
                                double number_density, double eta, int dim, double rho = 2700.0) {
  io::Snapshot s;
  auto& p = s.particles;
  p.resize(points.size());
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::material_id, Field::particle_id, Field::density})
    p.require(f);
  const double h = eta * std::pow(1.0 / number_density, 1.0 / dim);
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      p.vec(Field::position)[c][i] = points[i][static_cast<std::size_t>(c)];
    p.real(Field::mass)[i] = rho / number_density;
    p.real(Field::density)[i] = rho;
    p.real(Field::smoothing_length)[i] = h;
    p.integer(Field::material_id)[i] = 103;
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
  }
  s.header.dimension = dim;
  return s;
}

}  // namespace sph::test
