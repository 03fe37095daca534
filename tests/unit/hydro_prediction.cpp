// The drift of an inactive particle's density and h (physics/hydro/prediction.hpp) against the
// SPH sums at the drifted positions, in a homologous flow v = a x on a cubic lattice, where
// both sides are known exactly:
//  - the SPH div v of a linear field is tr A = 3a exactly at every particle (tr M = 3 for any
//    arrangement, tests/unit/hydro_velocity_gradients.cpp), so the prediction is
//    rho0 exp(-3 a dt) and h0 exp(a dt);
//  - drifting every position by v dt scales the lattice by s = 1 + a dt, and an interior
//    particle's converged h and summed density scale as s and s^-3 (the sums are scale-free).
// So rho_pred / rho_sum = exp(-3 a dt) s^3 and h_pred / h_sum = exp(a dt) / s, exactly, up to
// the h solve's tolerance (h_tolerance 1e-10 here, and d ln rho / d ln h = -3 (1 - Omega) is
// small inside the lattice) and round-off: tolerance 1e-9. The second-order difference itself,
// 3/2 (a dt)^2 = 1.5e-4 at a dt = 0.01, is what the drift costs and is far above it.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/prediction.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "support/independent_sph.hpp"

namespace {

using sph::Field;
using sph::Particles;

Particles lattice(int n, double a) {
  Particles p(static_cast<std::size_t>(n * n * n));
  sph::test::require_hydro_fields(p);
  auto x = p.vec(Field::position);
  auto v = p.vec(Field::velocity);
  const double half = 0.5 * (n - 1);
  std::size_t i = 0;
  for (int ia = 0; ia < n; ++ia)
    for (int ib = 0; ib < n; ++ib)
      for (int ic = 0; ic < n; ++ic, ++i) {
        const double r[3] = {ia - half, ib - half, ic - half};
        for (int k = 0; k < 3; ++k) {
          x[k][i] = r[k];
          v[k][i] = a * r[k];
        }
        p.real(Field::mass)[i] = 1.0;
        p.real(Field::smoothing_length)[i] = 1.487;
        p.real(Field::internal_energy)[i] = 1.0;
      }
  return p;
}

TEST(HydroPrediction, DriftedDensityAndHMatchTheSumsInAHomologousFlow) {
  const int n = 12;
  for (double a : {0.01, -0.01}) {
    SCOPED_TRACE(a);
    const double dt = 1.0, s = 1 + a * dt;
    sph::scene::HydroConfig hydro;
    hydro.h_tolerance = 1e-10;
    Particles p = lattice(n, a);
    sph::tree::NeighbourSearch ns;
    sph::physics::compute_density(p, ns, hydro, 3);
    Particles predicted = p;
    sph::physics::predict_density_and_h(predicted, dt, 3);
    // Drift the positions and sum again, starting the h solve from the predicted h.
    Particles summed = predicted;
    auto x = summed.vec(Field::position);
    for (int k = 0; k < 3; ++k)
      for (double& xi : x[k]) xi *= s;
    sph::tree::NeighbourSearch ns2;
    sph::physics::compute_density(summed, ns2, hydro, 3);
    const double half = 0.5 * (n - 1);
    std::size_t inside = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double H = 1.936492 * summed.real(Field::smoothing_length)[i];
      bool interior = true;
      for (int k = 0; k < 3; ++k) interior = interior && std::abs(x[k][i]) + H < half * s;
      if (!interior) continue;
      ++inside;
      EXPECT_NEAR(p.real(Field::velocity_divergence)[i], 3 * a, 1e-12);
      const double rho_ratio = predicted.real(Field::density)[i] / summed.real(Field::density)[i];
      const double h_ratio =
          predicted.real(Field::smoothing_length)[i] / summed.real(Field::smoothing_length)[i];
      EXPECT_NEAR(rho_ratio, std::exp(-3 * a * dt) * s * s * s, 1e-9) << i;
      EXPECT_NEAR(h_ratio, std::exp(a * dt) / s, 1e-9) << i;
      EXPECT_GT(std::abs(rho_ratio - 1), 1e-4) << i;  // the drift's own second-order error
    }
    EXPECT_GE(inside, 8u);
  }
  // A mask drifts only the selected particles.
  Particles q = lattice(4, 0.01);
  sph::scene::HydroConfig hydro;
  sph::tree::NeighbourSearch ns;
  sph::physics::compute_density(q, ns, hydro, 3);
  Particles r = q;
  std::vector<std::uint8_t> sel(q.size(), 0);
  sel[5] = 1;
  sph::physics::predict_density_and_h(r, 1.0, 3, sel);
  for (std::size_t i = 0; i < q.size(); ++i)
    EXPECT_EQ(r.real(Field::density)[i] == q.real(Field::density)[i], i != 5) << i;
}

}  // namespace
