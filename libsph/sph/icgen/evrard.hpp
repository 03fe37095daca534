#pragma once
// Initial conditions of the Evrard (1988, MNRAS 235, 911) adiabatic collapse: a cold gas sphere
// of mass M and radius R with rho(r) = M / (2 pi R^2 r) (so M(r) = M (r/R)^2), at rest, with
// uniform specific internal energy u = 0.05 G M / R, gamma = 5/3 (from the scene's
// [materials.0]). In units G = M = R = 1 (VALIDATION.md): E_pot(0) = -2/3 (= -int G M(r) dm / r
// = -2 G M^2 / R^4 int r^2 dr), E_int(0) = 0.05, E_tot(0) = -0.6167.
//
// Placement: an FCC lattice (lattice.hpp) cut to the unit sphere, equal-mass particles, each
// moved radially r0 -> R r0^(3/2). A uniform sphere encloses the fraction r0^3 of its points
// within r0, and the target profile the fraction (r/R)^2, so the map makes the enclosed mass
// follow M (r/R)^2 exactly in the mean (the radial-stretching set-up of Evrard 1988 and of
// SWIFT's and Phantom's examples). h = eta (m / rho(r))^(1/3) from the analytic density;
// IDs 1..N, material 0 (ideal gas).
#include <cstddef>

#include "sph/io/snapshot.hpp"

namespace sph::icgen {

struct EvrardSpec {
  std::size_t n_side = 12;  ///< FCC cells across the diameter 2 of the unstretched sphere
  double mass = 1.0;        ///< M
  double radius = 1.0;      ///< R
  double u = 0.05;          ///< specific internal energy (0.05 G M / R with G = 1)
  double eta = 1.2348;      ///< h = eta (m/rho)^(1/3); cubic spline 1.2348 -> 48 neighbours
};

/// The EvrardSpec whose particle number is closest to `total` (about 2.09 n_side^3).
EvrardSpec evrard_spec_for_particles(std::size_t total);
io::Snapshot make_evrard(const EvrardSpec& spec);

/// Potential energy of the continuous profile, -2/3 G M^2 / R.
double evrard_potential_energy(const EvrardSpec& spec, double G = 1.0);

}  // namespace sph::icgen
