#pragma once
// Per-particle time-step criteria; the global step is their minimum. Kept per particle so
// that power-of-two time-step bins can follow without changing the criteria.
//   CFL:          dt_i = 2 cfl H_i / v_sig,i       (SWIFT's form, H = gamma_K h)
//   acceleration: dt_i = accel_factor sqrt(h_i / |a_i|)  (Monaghan 1992, sec. 10)
//   energy:       dt_i = u_change (max(u_i, 0) + P_i/rho_i + u_floor) / |du_i/dt|  where u
//                 falls. du/dt = -(P/rho) div v + heating, so on this scale the criterion
//                 limits the relative change of u or of the volume per step (for an ideal gas
//                 the scale is gamma u). With u alone, expanding compressed Tillotson material
//                 (cold pressure > 0 at u ~ 0, and u may go below 0 there: leapfrog.hpp) set
//                 steps of 0.02 s in a giant impact whose CFL step is ~20 s.
//                 u_floor (1e-3 of the mean u, at least 0) keeps the step finite where P <= 0.
//                 With [strength] (solid_scale) the scale is max(u, 0) + (|P| + |S|)/rho: a
//                 solid in tension (P < 0) at u ~ 0, whose u changes by -(P/rho) div v and by
//                 the stress work S:eps_dot/rho, would otherwise have a scale of 0 (a step of 0
//                 for a body at rest at its reference density, where u = P = 0).
//   density:      dt_i = u_change rho_i / |d rho_i/dt|  with the continuity density only:
//                 rho changes by at most that fraction per step. Explicit kicks of
//                 d rho/dt = -rho div v are stable only for dt |div v| < 2; an impact's
//                 expanding ejecta (div v ~ 1e3/s against a CFL step of 1e-4 s: their
//                 sound speed has fallen with their density) were kicked to rho < 0.
#include <algorithm>
#include <cstddef>
#include <limits>

#include "sph/core/particles.hpp"

namespace sph::integrator {

struct TimeStepCriteria {
  double cfl = 0.2;
  double accel_factor = 0.25;
  double u_change = 0.25;
  double u_floor = 0;  ///< J/kg
  double kernel_gamma = 1.936492;
  bool solid_scale = false;  ///< [strength]: the energy scale takes |P| and |S| (above)
  bool continuity = false;   ///< the continuity density: the density criterion applies
};

/// The particle criteria apart (infinity where one does not apply).
struct CriterionSteps {
  double cfl = std::numeric_limits<double>::infinity();
  double acceleration = std::numeric_limits<double>::infinity();
  double energy = std::numeric_limits<double>::infinity();
  double density = std::numeric_limits<double>::infinity();
  double min() const { return std::min({cfl, acceleration, energy, density}); }
};

/// What set a step: one of the criteria, or a cap (dt_max, an output or the end time).
/// `stress`: [strength]'s stress-change criterion (physics/strength/strength.hpp); `damage`:
/// [fracture]'s damage-growth criterion (physics/fracture/fracture.hpp).
enum class StepLimit {
  cfl,
  acceleration,
  energy,
  density,
  gravity,
  stress,
  damage,
  dt_max,
  output
};
inline constexpr std::size_t step_limit_count = 9;
inline constexpr const char* step_limit_names[step_limit_count] = {
    "CFL",    "acceleration", "energy", "density",     "gravity",
    "stress", "damage",       "dt_max", "output times"};

CriterionSteps particle_criteria(const Particles& p, std::size_t i, const TimeStepCriteria& c,
                                 bool hydro);
/// Each criterion's minimum over particles (exact: does not depend on the thread count).
CriterionSteps global_criteria(const Particles& p, const TimeStepCriteria& c, bool hydro);

/// The particle's time step (infinity when no criterion applies).
double particle_time_step(const Particles& p, std::size_t i, const TimeStepCriteria& c, bool hydro);
/// Minimum over particles (exact: does not depend on the thread count).
double global_time_step(const Particles& p, const TimeStepCriteria& c, bool hydro);
/// The particle that sets the global step.
std::size_t argmin_time_step(const Particles& p, const TimeStepCriteria& c, bool hydro);

}  // namespace sph::integrator
