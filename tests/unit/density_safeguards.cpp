// The density stage's Omega safeguard is counted (physics::DensityStats::omega_floored), so
// that a run can report where its force stopped being the exact gradient of the density.
// Hand case: a particle with no neighbour within its support (held at h_max) has
// rho = m W(0, h) ~ h^-3, so h/(3 rho) drho/dh = -1 and Omega = 1 + (-1) = 0 exactly (up to
// round-off), below the 0.2 bound: it is replaced by 1 and counted. Particles of a lattice
// (about 100 neighbours) have Omega near 1 and are not.
#include <gtest/gtest.h>

#include <utility>

#include "sph/core/particles.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "support/independent_sph.hpp"

namespace {

using sph::Field;
using sph::Particles;

Particles lattice_and_loners(int n, int loners) {
  Particles p(static_cast<std::size_t>(n * n * n + loners));
  sph::test::require_hydro_fields(p);
  auto x = p.vec(Field::position);
  std::size_t i = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c, ++i) {
        x[0][i] = a;
        x[1][i] = b;
        x[2][i] = c;
      }
  for (int k = 0; k < loners; ++k, ++i) x[0][i] = 1000.0 * (k + 1);  // far from all
  for (std::size_t j = 0; j < p.size(); ++j) {
    p.real(Field::mass)[j] = 1.0;
    p.real(Field::smoothing_length)[j] = 1.5;
    p.real(Field::internal_energy)[j] = 1.0;
  }
  return p;
}

TEST(DensitySafeguards, OmegaOfAnIsolatedParticleIsReplacedAndCounted) {
  sph::scene::HydroConfig hydro;
  hydro.h_max = 3.0;  // the loners cannot reach a neighbour 1000 away
  for (int loners : {0, 2}) {
    Particles p = lattice_and_loners(8, loners);
    sph::tree::NeighbourSearch ns;
    const auto stats = sph::physics::compute_density(p, ns, hydro, 3);
    EXPECT_EQ(stats.omega_floored, static_cast<std::size_t>(loners));
    const auto om = std::as_const(p).real(Field::grad_h);
    for (std::size_t i = 512; i < p.size(); ++i) EXPECT_EQ(om[i], 1.0) << i;
    for (std::size_t i = 0; i < 512; ++i) EXPECT_GT(om[i], 0.2) << i;
  }
}

}  // namespace
