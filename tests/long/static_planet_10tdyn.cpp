// Static planet, the full length (issue 6, VALIDATION.md): as
// tests/validation/static_planet.cpp (2000 particles, 2 t_dyn) but 5000 particles and 10 t_dyn
// without damping. A two-layer Mars-mass body (iron core 30%, granite mantle), placed by SEA
// shells and relaxed by icgen's relax_body (8 t_dyn, damping 0.5 t_dyn, u held), then evolved
// by run_scene without damping (hydro Wendland C2, AV alpha 1 beta 2 Balsara, tree gravity, u
// evolving) for 10 t_dyn. Criteria: RMS speed below 1% of v_esc at every snapshot, the radius
// containing 90% of the mass within 1% of its relaxed value, and the core-mantle boundary sharp: no
// iron particle more than `depth` beyond the profile's r_cmb and no granite particle more than
// `depth` inside it, depth = one core particle spacing s = (m / rho_core(r_cmb))^(1/3) (a particle
// that moved by one spacing has changed layer). Both with the standard density estimate and with
// the interface one ([hydro] density_estimate, the same for relaxing and evolving). Measured
// numbers are printed (see the commit message and the note in relax.hpp's report).
#include <gtest/gtest.h>

#include "support/static_planet_check.hpp"

namespace {

using sph::test::run_static_planet;

TEST(StaticPlanetLong, RelaxedMarsStaysStillForTenDynamicalTimes) {
  run_static_planet(5000, 8.0, 10.0, sph::scene::DensityEstimate::standard);
}

// The same with the interface density estimate (physics/hydro/interface.hpp), relaxed and
// evolved.
TEST(StaticPlanetLong, InterfaceEstimateRelaxedMarsStaysStillForTenDynamicalTimes) {
  run_static_planet(5000, 8.0, 10.0, sph::scene::DensityEstimate::interface);
}

// With individual time steps (issue 20): the same body, the same criteria.
TEST(StaticPlanetLong, InterfaceEstimateRelaxedMarsStaysStillForTenDynamicalTimesWithTimeBins) {
  run_static_planet(5000, 8.0, 10.0, sph::scene::DensityEstimate::interface, true);
}

}  // namespace
