#pragma once
// Hydrostatic layered planets (what `icgen profile` computes and `icgen body` fills with
// particles). Spherical, non-rotating, Newtonian:
//   dm/dr = 4 pi r^2 rho,   dP/dr = -G m rho / r^2,   rho = rho_layer(P, T)
// integrated inward from the surface, where P and T are given, with an adaptive GSL ODE
// driver; layer boundaries are where m reaches the layer's enclosed mass; the unknown (radius
// for a given mass, or mass for a given radius) is found by Brent root finding so that the
// mass left at the centre vanishes, |m(0)| / M <= tolerance. See profile.cpp for the method.
#include <optional>
#include <vector>

#include "sph/core/constants.hpp"
#include "sph/icgen/profile_eos.hpp"
#include "sph/icgen/profile_thermal.hpp"

namespace sph::icgen {

struct ProfileLayer {
  LayerEos eos;
  double mass_fraction = 0.0;  ///< of the total mass; the layers' fractions sum to 1
  Thermal thermal;
};

struct ProfileSpec {
  std::vector<ProfileLayer> layers;  ///< innermost first
  std::optional<double> mass;        ///< kg: give exactly one of mass and radius
  std::optional<double> radius;      ///< m
  /// Pa. Must be > 0 (the solver integrates ln P). 1 bar: the order of an atmosphere at a
  /// rocky surface, and 1e-6 of the central pressure of a Mars-size body, so the structure
  /// does not depend on it at the 1e-5 level.
  double surface_pressure = 1.0e5;
  double surface_temperature = 300.0;  ///< K, > 0
  double gravitational_constant = constants::G;  ///< override for dimensionless tests
  /// Requested relative accuracy of the root: |m(r = 0)| / M.
  double tolerance = 1.0e-6;
  /// Rows in the sampled profile (about; each layer gets rows in proportion to the mean of its
  /// shares of the radius and of the mass, at least 16, uniform in r within the layer; both
  /// sides of every boundary).
  int rows = 1000;
};

/// One row of the profile.
struct ProfilePoint {
  double r = 0, m = 0, rho = 0, P = 0, T = 0, u = 0;
  int material_id = -1;
  int layer = 0;  ///< index into the spec's layers, innermost 0
};

struct Profile {
  /// Rows centre first (r = 0) to the surface, r non-decreasing; at each layer boundary two
  /// rows at the same r: the inner material's, then the outer one's (P, T continuous, rho
  /// jumps).
  std::vector<ProfilePoint> points;
  double mass = 0, radius = 0;
  std::vector<double> layer_radii;   ///< outer radius of each layer, innermost first
  std::vector<double> P_boundaries;  ///< pressure at each layer's outer radius (last: P_s)
  std::vector<double> T_boundaries;  ///< temperature at each layer's outer radius
  std::vector<int> material_ids;     ///< per layer
  double P_center = 0, rho_center = 0, T_center = 0;
  double moment_of_inertia_factor = 0;  ///< I / (M R^2), I = (8 pi / 3) int rho r^4 dr
  double tolerance = 0;                 ///< the requested |m(0)| / M
  double centre_mass_residual = 0;      ///< the achieved |m(0)| / M
  double ode_relative_tolerance = 0, ode_absolute_tolerance = 0;
  int root_iterations = 0;

  /// Index of the layer holding radius r (at a boundary, the inner layer; beyond the surface,
  /// the outermost).
  int layer_at(double r) const;
  /// The profile at radius r, linearly interpolated between rows of one layer (never across
  /// a density jump; m linear in r^3, exact for a uniform shell). `layer` < 0 picks
  /// layer_at(r), else the given layer's side of a boundary. r is clamped to [0, radius].
  /// O(log rows).
  ProfilePoint at(double r, int layer = -1) const;
  /// The radius enclosing mass m (0 <= m <= mass), interpolated linearly in r^3 (exact for
  /// uniform density).
  double radius_enclosing(double m) const;
};

/// Solve for the hydrostatic structure. Throws InputError for an unusable spec (naming the
/// field and value) and NumericalError if the integration or the root finding fails.
/// Not thread-safe: GSL's error handler is switched off while it runs.
Profile solve_profile(const ProfileSpec& spec);

}  // namespace sph::icgen
