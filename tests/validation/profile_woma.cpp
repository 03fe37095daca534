// Profiles against WoMa (Ruiz-Bonilla et al. 2021), the code giant-impact papers build their
// bodies with, and against our own converged solution.
//
// Reference: WoMa at commit 223030318ef1 run here (outside the repository) with Debian's numba,
// unchanged, with the same Tillotson parameters (all eleven fields of iron, granite and basalt
// equal ours, c_v included), P_s = 1e5 Pa, T_s = 300 K, T = K rho^A anchored at each layer's
// top. WoMa integrates with explicit Euler on a fixed grid of num_prof steps; its values below
// are Richardson extrapolations (order 1) of runs at num_prof = 1000 ... 32000 (planetesimal:
// six levels, observed order 1.00, remaining uncertainty 1e-8 to 1e-7) and 1000, 2000, 4000
// (two layers: its layer boundary snaps to the grid and its final mass re-fit moves M by up to
// 7e-4, so the extrapolation is uncertain by ~1e-5 to 1e-4 in R and 3e-4 to 4e-3 in the rest).
// WoMa's G is 6.67408e-11 against our 6.67430e-11 (CODATA 2018): at a fixed radius P_c scales
// with G, so the planetesimal's P_c is compared after scaling WoMa's by the ratio.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/core/constants.hpp"
#include "sph/icgen/profile.hpp"
#include "sph/icgen/profile_materials.hpp"

namespace {

using namespace sph::icgen;
namespace constants = sph::constants;

constexpr double G_woma = 6.67408e-11;

ProfileSpec planetesimal(double exponent, bool isothermal) {
  ProfileSpec spec;
  const Thermal t = isothermal ? Thermal{ThermalKind::isothermal, 0.0}
                               : Thermal{ThermalKind::power_law, exponent};
  spec.layers = {ProfileLayer{builtin_layer_eos(101, "granite"), 1.0, t}};
  spec.radius = 100e3;
  return spec;
}

TEST(ProfileWoMa, GranitePlanetesimalOfRadius100km) {
  // WoMa converged to 7+ digits: a bound of 1e-6 on M, rho_c, T_c, I/(M R^2) (measured
  // agreement 5e-9 to 3e-8 at our default tolerance) and 2e-6 on the G-scaled P_c (measured
  // 4e-7: P_c is not exactly proportional to G through the density's pressure dependence).
  struct Ref {
    double exponent;
    bool isothermal;
    double M, P_c, rho_c, T_c, I;
  };
  const Ref refs[] = {
      {0, true, 1.052387983e19, 8925133.084, 2513.230581, 300.0, 0.399974535},
      {1, false, 1.05237346e19, 8924768.16, 2513.14388, 300.1567247, 0.3999761201},
      {2, false, 1.052360626e19, 8924445.389, 2513.067288, 300.2952266, 0.3999775137},
  };
  for (const Ref& r : refs) {
    const Profile p = solve_profile(planetesimal(r.exponent, r.isothermal));
    const double Pc_woma = r.P_c * constants::G / G_woma;
    EXPECT_NEAR(p.mass / r.M, 1.0, 1e-6) << "power=" << r.exponent;
    EXPECT_NEAR(p.P_center / Pc_woma, 1.0, 2e-6) << "power=" << r.exponent;
    EXPECT_NEAR(p.rho_center / r.rho_c, 1.0, 1e-6) << "power=" << r.exponent;
    EXPECT_NEAR(p.T_center / r.T_c, 1.0, 1e-6) << "power=" << r.exponent;
    EXPECT_NEAR(p.moment_of_inertia_factor / r.I, 1.0, 1e-6) << "power=" << r.exponent;
  }
}

struct TwoLayerRef {
  int mantle;
  double mass_earths, exponent;
  double R, R_core, P_c, rho_c, T_c, I;
};

// WoMa's extrapolated values (see the file note for their uncertainty).
const TwoLayerRef two_layer_refs[] = {
    {101, 1.0, 1, 6221824.903, 3145132.242, 4.688457732e11, 15813.84142, 1071.685761, 0.3161660571},
    {101, 1.0, 2, 6273800.943, 3171406.144, 4.518328753e11, 15394.67916, 3578.360123, 0.316779289},
    {103, 1.0, 1, 6453183.256, 3165287.4, 4.379514552e11, 15535.67969, 889.6052921, 0.3156855756},
    {103, 1.0, 2, 6485287.236, 3187518.336, 4.288223444e11, 15272.87166, 2532.601759, 0.3163394498},
    {101, 0.107, 1, 3372404.315, 1706437.255, 5.808877128e10, 9909.71643, 545.7563741,
     0.3288050965},
    {101, 0.107, 2, 3385851.879, 1713241.73, 5.708329117e10, 9786.187439, 952.5810592,
     0.3292986839},
    {103, 0.107, 1, 3413516.216, 1708465.079, 5.680695383e10, 9886.353716, 490.1607169,
     0.3299299051},
    {103, 0.107, 2, 3421670.001, 1714256.457, 5.62089083e10, 9801.125743, 780.2403387, 0.330406381},
};

ProfileSpec two_layer(const TwoLayerRef& r, double tolerance, int rows) {
  ProfileSpec spec;
  const Thermal t{ThermalKind::power_law, r.exponent};
  spec.layers = {ProfileLayer{builtin_layer_eos(100, "iron"), 0.3, t},
                 ProfileLayer{builtin_layer_eos(r.mantle, "mantle"), 0.7, t}};
  spec.mass = r.mass_earths * constants::earth_mass;
  spec.tolerance = tolerance;
  spec.rows = rows;
  return spec;
}

TEST(ProfileWoMa, IronGraniteAndIronBasaltEarthsAndMarsesPower1And2) {
  // Bounds: WoMa's own extrapolation uncertainty with a margin, since its fixed-grid boundary
  // cannot check tighter: 1.5e-4 on R (its uncertainty <= 1.2e-4; measured agreement <= 5.5e-5),
  // 3e-3 on R_core, 5e-3 on P_c, 2e-3 on rho_c, T_c and I (measured <= 8.4e-4, 1.4e-3,
  // 3.9e-4, 7.8e-4, 3.3e-4; each inside WoMa's uncertainty, with either sign).
  for (const TwoLayerRef& r : two_layer_refs) {
    const Profile p = solve_profile(two_layer(r, 1e-6, 1000));
    const std::string what = std::to_string(r.mantle) + " " + std::to_string(r.mass_earths) +
                             " power=" + std::to_string(r.exponent);
    EXPECT_NEAR(p.radius / r.R, 1.0, 1.5e-4) << what;
    EXPECT_NEAR(p.layer_radii[0] / r.R_core, 1.0, 3e-3) << what;
    EXPECT_NEAR(p.P_center / r.P_c, 1.0, 5e-3) << what;
    EXPECT_NEAR(p.rho_center / r.rho_c, 1.0, 2e-3) << what;
    EXPECT_NEAR(p.T_center / r.T_c, 1.0, 2e-3) << what;
    EXPECT_NEAR(p.moment_of_inertia_factor / r.I, 1.0, 2e-3) << what;
  }
}

TEST(ProfileWoMa, DefaultSettingsAreWithin1e4OfTheConvergedSolution) {
  // The 1e-4 against the converged solution, which WoMa cannot supply for two layers:
  // ours at its defaults (|m(0)|/M <= 1e-6, 1000 rows) against ours at 1e-10 and 20 000 rows.
  // Converged because the adaptive rk8pd error control (1e-10 relative) and the root tolerance
  // bound the error and do not depend on the rows, which only sample the solution: the
  // central values, radii and I (integrated in the ODE) move by < 1e-7 between the two.
  for (const TwoLayerRef& r : two_layer_refs) {
    const Profile d = solve_profile(two_layer(r, 1e-6, 1000));
    const Profile c = solve_profile(two_layer(r, 1e-10, 20000));
    const std::string what = std::to_string(r.mantle) + " " + std::to_string(r.mass_earths) +
                             " power=" + std::to_string(r.exponent);
    EXPECT_NEAR(d.radius / c.radius, 1.0, 1e-4) << what;
    EXPECT_NEAR(d.layer_radii[0] / c.layer_radii[0], 1.0, 1e-4) << what;
    EXPECT_NEAR(d.P_center / c.P_center, 1.0, 1e-4) << what;
    EXPECT_NEAR(d.rho_center / c.rho_center, 1.0, 1e-4) << what;
    EXPECT_NEAR(d.T_center / c.T_center, 1.0, 1e-4) << what;
    EXPECT_NEAR(d.moment_of_inertia_factor / c.moment_of_inertia_factor, 1.0, 1e-4) << what;
  }
}

}  // namespace
