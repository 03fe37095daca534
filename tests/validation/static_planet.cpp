// Static planet (issue 6, VALIDATION.md): a two-layer Mars-mass body (iron core 30%, granite
// mantle), 2000 particles, placed by SEA shells and relaxed by icgen's relax_body (6 t_dyn,
// damping 0.5 t_dyn, u held), then evolved by run_scene without damping (hydro Wendland C2,
// AV alpha 1 beta 2 Balsara, tree gravity, u evolving) for 2 t_dyn here (10 t_dyn in
// tests/long/static_planet_10tdyn.cpp). Criteria: RMS speed below 1% of v_esc at every
// snapshot, the radius containing 90% of the mass within 1% of its relaxed value, and the
// core-mantle boundary sharp: no iron particle more than `depth` beyond the profile's r_cmb and
// no granite particle more than `depth` inside it, depth = one core particle spacing
// s = (m / rho_core(r_cmb))^(1/3) (a particle that moved by one spacing has changed layer).
// Both with the standard density estimate and with the interface one ([hydro]
// density_estimate, the same for relaxing and evolving). Measured numbers are printed (see the
// commit message and the note in relax.hpp's report).
#include <gtest/gtest.h>

#include "support/static_planet_check.hpp"

namespace {

using sph::test::run_static_planet;

TEST(StaticPlanet, RelaxedMarsStaysStillForTwoDynamicalTimes) {
  run_static_planet(2000, 6.0, 2.0, sph::scene::DensityEstimate::standard);
}

// The same with the interface density estimate (physics/hydro/interface.hpp), relaxed and
// evolved: what `icgen body --relax` makes and samples/giant-impact/scene.toml runs.
TEST(StaticPlanet, InterfaceEstimateRelaxedMarsStaysStillForTwoDynamicalTimes) {
  run_static_planet(2000, 6.0, 2.0, sph::scene::DensityEstimate::interface);
}

// With individual time steps (issue 20): the same body, the same criteria.
TEST(StaticPlanet, InterfaceEstimateRelaxedMarsStaysStillWithTimeBins) {
  run_static_planet(2000, 6.0, 2.0, sph::scene::DensityEstimate::interface, true);
}

}  // namespace
