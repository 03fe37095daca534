#include "sph/integrator/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph::integrator {
namespace {

// |S| (Frobenius) of a particle's deviatoric stress, 0 where the field is absent.
double deviatoric_norm(const Particles& p, std::size_t i) {
  if (!p.has(Field::deviatoric_stress)) return 0.0;
  double s2 = 0;
  for (int k = 0; k < 6; ++k) {
    const double s = p.component(Field::deviatoric_stress, k)[i];
    s2 += (k < 3 ? 1.0 : 2.0) * s * s;
  }
  return std::sqrt(s2);
}

}  // namespace

CriterionSteps particle_criteria(const Particles& p, std::size_t i, const TimeStepCriteria& c,
                                 bool hydro) {
  CriterionSteps dt;
  if (!hydro) return dt;
  const double h = p.real(Field::smoothing_length)[i];
  const double vsig = p.real(Field::signal_velocity)[i];
  if (vsig > 0) dt.cfl = 2.0 * c.cfl * c.kernel_gamma * h / vsig;
  const auto a = p.vec(Field::acceleration);
  const double amag = std::sqrt(a.x[i] * a.x[i] + a.y[i] * a.y[i] + a.z[i] * a.z[i]);
  if (amag > 0) dt.acceleration = c.accel_factor * std::sqrt(h / amag);
  const double u = p.real(Field::internal_energy)[i];
  const double du = p.real(Field::internal_energy_rate)[i];
  if (du < 0) {
    // The adiabatic part of du/dt is -(P/rho) div v: on the scale u + P/rho the criterion
    // bounds the relative volume change per step where u alone would vanish (time_step.hpp).
    double w = 0;
    if (p.has(Field::pressure) && p.has(Field::density)) {
      const double P = p.real(Field::pressure)[i];
      w = c.solid_scale ? (std::abs(P) + deviatoric_norm(p, i)) : std::max(P, 0.0);
      w /= p.real(Field::density)[i];
    }
    // max(u, 0): u may lie below 0 where its material allows it (Tillotson, leapfrog.hpp);
    // there the scale is the adiabatic one, P/rho.
    dt.energy = c.u_change * (std::max(u, 0.0) + w + c.u_floor) / -du;
  }
  if (c.continuity) {
    const double rate = std::abs(p.real(Field::density_rate)[i]);
    if (rate > 0) dt.density = c.u_change * p.real(Field::density)[i] / rate;
  }
  return dt;
}

double particle_time_step(const Particles& p, std::size_t i, const TimeStepCriteria& c,
                          bool hydro) {
  return particle_criteria(p, i, c, hydro).min();
}

CriterionSteps global_criteria(const Particles& p, const TimeStepCriteria& c, bool hydro) {
  double cfl = std::numeric_limits<double>::infinity(), acc = cfl, energy = cfl, density = cfl;
  const std::size_t n = p.size();
  if (hydro) {
#pragma omp parallel for reduction(min : cfl, acc, energy, density) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const CriterionSteps d = particle_criteria(p, i, c, hydro);
      cfl = std::min(cfl, d.cfl);
      acc = std::min(acc, d.acceleration);
      energy = std::min(energy, d.energy);
      density = std::min(density, d.density);
    }
  }
  return {cfl, acc, energy, density};
}

double global_time_step(const Particles& p, const TimeStepCriteria& c, bool hydro) {
  return global_criteria(p, c, hydro).min();
}

std::size_t argmin_time_step(const Particles& p, const TimeStepCriteria& c, bool hydro) {
  std::size_t best = 0;
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = particle_time_step(p, i, c, hydro);
    if (d < dt) {
      dt = d;
      best = i;
    }
  }
  return best;
}

}  // namespace sph::integrator
