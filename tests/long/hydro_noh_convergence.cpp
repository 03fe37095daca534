// Noh 3D at three resolutions (long suite): the peak post-shock density rises toward 64 as
// the lattice is refined (16, 24, 32 FCC cells across the sphere: 8.6k, 29k, 69k particles).
#define SPH_NOH_LONG
#include "validation/hydro_noh.cpp"

TEST(HydroNohLong, PeakDensityRisesTowardSixtyFour) {
  const NohMeasured a = run_noh(16), b = run_noh(24), c = run_noh(32);
  EXPECT_GT(b.rho_peak, a.rho_peak);
  EXPECT_GT(c.rho_peak, b.rho_peak);
  EXPECT_LT(c.rho_peak, 1.1 * 64);
}
