// Noh 3D at three resolutions (long suite): 16, 24, 32 FCC cells across the sphere (8.6k,
// 29k, 69k particles). Against the exact solution (validation/hydro_noh.cpp states it):
//  - the shock radius from the shocked mass, R_m - t/3, falls with h at least at first order,
//    the rate SPH reaches at shocks (VALIDATION.md: L1 ~ h): each refinement must cut it by at
//    least the ratio of the lattice spacings (16/24 = 0.67, 24/32 = 0.75). Measured +0.088,
//    +0.051, +0.035 (orders 1.4, 1.3);
//  - the post-shock density (0.5 R_s < r < R_s, exact 64) approaches 64: its error falls with
//    each refinement, at an order of at least 0.5 (wall heating converges slower than the
//    shock position: the heated core spans a fixed number of particles, Noh 1987). Measured
//    20.1, 31.7, 39.9 (errors 44, 32, 24: orders 0.76, 1.0);
//  - no shell above 64 + 10%.
#define SPH_NOH_LONG
#include "validation/hydro_noh.cpp"

TEST(HydroNohLong, ShockPositionAndPostShockDensityConverge) {
  const std::size_t n[3] = {16, 24, 32};
  NohMeasured m[3] = {run_noh(n[0]), run_noh(n[1]), run_noh(n[2])};
  for (int k = 1; k < 3; ++k) {
    const double ratio = static_cast<double>(n[k - 1]) / static_cast<double>(n[k]);
    const double e0 = m[k - 1].shock_radius_from_mass - kT / 3;
    const double e1 = m[k].shock_radius_from_mass - kT / 3;
    const double d0 = 64 - m[k - 1].rho_shell, d1 = 64 - m[k].rho_shell;
    std::printf(
        "%zu -> %zu cells: R_m - t/3 %.4f -> %.4f (order %.2f), 64 - <rho> %.2f -> %.2f "
        "(order %.2f)\n",
        n[k - 1], n[k], e0, e1, std::log(e0 / e1) / std::log(1 / ratio), d0, d1,
        std::log(d0 / d1) / std::log(1 / ratio));
    EXPECT_LT(std::abs(e1), ratio * std::abs(e0));
    EXPECT_LT(d1, std::pow(ratio, 0.5) * d0);
    EXPECT_GT(d1, 0.0);
  }
  for (const auto& x : m) EXPECT_LT(x.rho_peak, 1.1 * 64);
}
