// Sedov-Taylor 3D on a 32^3 lattice (long suite, ~3 min on 2 cores): the same checks as
// tests/validation/hydro_sedov.cpp, with the peak of the shell-averaged density also held to
// 4% (measured -3.2%: the peak of a profile smeared over h = 0.039 sits ~h inside R).
#define SPH_SEDOV_LONG
#include "validation/hydro_sedov.cpp"

TEST(HydroSedovLong, Lattice32ShockRadiusEnergyMomentum) { check_sedov(32, 0.04); }
