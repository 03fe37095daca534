#pragma once
// Small particle sets for tests.
#include <cstdint>
#include <random>

#include "sph/core/particles.hpp"

namespace sph::test {

/// n particles with every field a snapshot carries filled with distinct random values.
inline Particles random_particles(std::size_t n, std::uint64_t seed = 42) {
  Particles p(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::density, Field::pressure, Field::particle_id,
                  Field::material_id})
    p.require(f);
  auto x = p.vec(Field::position);
  auto v = p.vec(Field::velocity);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      x[c][i] = 1e6 * (unit(rng) - 0.5);
      v[c][i] = 1e3 * (unit(rng) - 0.5);
    }
  for (std::size_t i = 0; i < n; ++i) {
    p.real(Field::mass)[i] = 1e20 * (1 + unit(rng));
    p.real(Field::smoothing_length)[i] = 1e4 * (1 + unit(rng));
    p.real(Field::internal_energy)[i] = 1e6 * unit(rng);
    p.real(Field::density)[i] = 3000 * (1 + unit(rng));
    p.real(Field::pressure)[i] = 1e9 * unit(rng);
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
    p.integer(Field::material_id)[i] = (i % 2) ? 100 : 101;
  }
  return p;
}

}  // namespace sph::test
