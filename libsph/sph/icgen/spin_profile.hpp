#pragma once
// A uniformly rotating layered body in hydrostatic equilibrium (`icgen profile --spin-period`),
// after WoMa's spinning-planet method (Ruiz-Bonilla et al. 2021, MNRAS 500, 2861): the body is
// a stack of nested homogeneous spheroidal shells whose surfaces are level surfaces of the
// gravitational plus centrifugal potential, and density and potential are iterated to
// agreement. Here the shells are Lagrangian: each keeps the mass it has in the spherical
// profile (so the total mass and every layer's mass fraction hold exactly), and the iteration
// finds their volumes (from the density the layer's EOS and thermal profile give at the
// shell's pressure) and shapes (equatorial and polar radius on one level of the potential).
// See spin_profile.cpp for the method and its accuracy.
#include <vector>

#include "sph/icgen/profile.hpp"

namespace sph::icgen {

struct SpinProfile {
  /// The spherical equivalent: every row at the volume-equivalent radius s = (a^2 c)^(1/3) of
  /// its level surface (so m_enc, rho, P, T, u are those of the level), layer_radii likewise.
  /// Place particles by it and stretch them onto the spheroids (spheroid_at).
  Profile equivalent;
  /// Per row of `equivalent`: the equatorial and polar semi-axes of the row's level surface.
  std::vector<double> equatorial, polar;
  double period = 0;                               ///< s
  double angular_velocity = 0;                     ///< rad/s, 2 pi / period
  double equatorial_radius = 0, polar_radius = 0;  ///< of the surface, m
  double flattening = 0;                           ///< 1 - polar / equatorial
  /// Per layer (innermost first): the equatorial and polar radii of its outer surface.
  std::vector<double> layer_equatorial_radii, layer_polar_radii;
  double J2 = 0;                       ///< (C - A) / (M a_eq^2)
  double polar_moment_of_inertia = 0;  ///< C, kg m^2
  double angular_momentum = 0;         ///< C Omega, kg m^2 / s
  int iterations = 0;
  /// Achieved: the largest |Phi_equator - Phi_pole| of a level over its |Phi|, and the largest
  /// relative change of a shell density in the last iteration.
  double potential_mismatch = 0, density_change = 0;

  /// Semi-axes (a, c) of the level surface of volume-equivalent radius s (interpolated in s).
  void spheroid_at(double s, double& a, double& c) const;
};

struct SpinOptions {
  double period = 0;  ///< s, > 0
  int max_iterations = 500;
  double tolerance = 1e-11;  ///< on the potential mismatch and the density change
};

/// The rotating body with the spherical profile's mass, layers and surface conditions.
/// `spherical` is solve_profile(spec). Throws InputError when the spin is faster than the body
/// can hold (the equator would shed mass) and NumericalError when the iteration does not
/// converge.
SpinProfile solve_spin_profile(const ProfileSpec& spec, const Profile& spherical,
                               const SpinOptions& options);

/// Gravitational potential (per unit density and G: multiply by G rho) at (R, z) of a
/// homogeneous oblate spheroid with equatorial semi-axis a >= polar semi-axis c, inside or
/// outside; exact (Chandrasekhar 1969, Ellipsoidal Figures of Equilibrium, ch. 3).
double spheroid_potential(double a, double c, double R, double z);

}  // namespace sph::icgen
