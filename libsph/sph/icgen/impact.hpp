#pragma once
// Two bodies on a collision course (what `icgen impact` does): the two-body Keplerian orbit of
// the bodies' centres of mass, traced back from contact (centres R_t + R_i apart, relative
// speed v_c, angle theta between the relative velocity and the line of centres, impact
// parameter b = sin theta) to an initial separation, in the centre-of-mass frame.
//   mu = G (M_t + M_i),  E = v_c^2 / 2 - mu / r_c (specific orbital energy),
//   h = r_c v_c b (specific angular momentum),  v_esc = sqrt(2 mu / r_c),
//   v_inf = sqrt(2 E) (E > 0; 0 for parabolic and bound orbits).
// At the initial distance r_0 the radial and tangential speeds follow from E and h,
// v_t = h / r_0, v_r = -sqrt(2 E + 2 mu / r_0 - h^2 / r_0^2) (approaching), and the time to
// contact is t = int_{r_c}^{r_0} dr / |v_r(r)| (GSL adaptive quadrature, with r = r_c + s^2
// so that a grazing contact at periapsis, b = 1, is not singular). One formula for elliptic,
// parabolic and hyperbolic orbits, and for head-on ones (h = 0).
// Frame: the impactor's relative velocity at the start is along +x, the impactor on the -x
// side and, for b > 0, at y > 0; the orbit lies in the x-y plane.
#include <array>
#include <optional>
#include <string>

#include "sph/core/constants.hpp"
#include "sph/io/snapshot.hpp"

namespace sph::icgen {

struct ImpactOrbitSpec {
  double mass_target = 0, mass_impactor = 0;  ///< kg
  double contact_distance = 0;                ///< r_c = R_t + R_i, m
  double contact_speed = 0;                   ///< v_c, m/s, > 0
  double impact_parameter = 0;                ///< b = sin(theta) in [0, 1]
  double initial_distance = 0;                ///< r_0 >= r_c, m
  double gravitational_constant = constants::G;
};

struct ImpactOrbit {
  double v_esc = 0, v_inf = 0, v_c = 0, b = 0, angle_deg = 0;
  double specific_energy = 0, specific_angular_momentum = 0, eccentricity = 0;
  double contact_time = 0;           ///< s from the initial state to contact
  double initial_speed = 0;          ///< |v| at r_0
  std::array<double, 3> r0{}, v0{};  ///< impactor minus target at the start
};

/// Throws InputError naming the option for a non-positive speed or mass, b outside [0, 1], an
/// initial distance below contact, or one beyond the apoapsis of a bound orbit
/// ("--separation"); NumericalError if the quadrature fails.
ImpactOrbit solve_impact_orbit(const ImpactOrbitSpec& spec);

enum class SpeedUnit { vesc, kms };

struct ImpactSetup {
  double speed = 0;
  SpeedUnit speed_unit = SpeedUnit::vesc;
  std::optional<double> angle_deg;  ///< exactly one of angle and impact parameter
  std::optional<double> impact_parameter;
  /// Initial distance of the centres in units of R_t + R_i. 3: the tidal acceleration of
  /// one body across the other, ~ 2 (M_o / M_s) (R_s / d)^3 of its self-gravity, is then
  /// below ~1 % for comparable bodies, while the time before contact stays a few dynamical
  /// times, so little run time is spent on the approach.
  double separation = 3.0;
  double gravitational_constant = constants::G;
  /// Where each spinning body's spin axis (its /Parameters "body:spin_axis", z as icgen body
  /// makes it) points in the impact frame (x: the initial relative velocity; the orbit lies
  /// in the x-y plane with its angular momentum along -z, so (0, 0, -1) spins with the orbit):
  /// the body is turned about its centre of mass, positions and velocities, by the
  /// smallest rotation that takes its axis there. Absent: as the file has it.
  std::optional<std::array<double, 3>> target_spin_axis, impactor_spin_axis;
};

/// A body's mass, centre of mass, mean velocity and radius. The radius is the profile's
/// (/Parameters "body:radius", written by `icgen body`) if the file has it, else the largest
/// distance of a particle from the centre of mass; `radius_source` says which.
struct BodySummary {
  double mass = 0, radius = 0;
  std::array<double, 3> com{}, com_velocity{};
  std::string radius_source;
};
BodySummary summarise_body(const io::Snapshot& body, const std::string& where);

struct ImpactResult {
  io::Snapshot snapshot;
  ImpactOrbit orbit;
  BodySummary target, impactor;
};

/// Place the bodies: each moved so that its centre of mass and mean velocity are those of the
/// orbit in the centre-of-mass frame; the target's IDs kept and the impactor's shifted by the
/// target's largest ID; materials kept; the orbit recorded as /Parameters "impact:*".
ImpactResult assemble_impact(const io::Snapshot& target, const io::Snapshot& impactor,
                             const ImpactSetup& setup);

}  // namespace sph::icgen
