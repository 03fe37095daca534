// The energy time-step criterion (sph/integrator/time_step.hpp) on the state that once made a
// giant impact crawl at 0.02 s steps: compressed iron expanding after the impact, its u clamped
// at 0 while the Tillotson cold pressure stays positive. The step must follow the relative
// volume change, u_change (P/rho) / |du/dt| = u_change / |div v| for adiabatic expansion,
// not collapse with u; and for an ideal gas it stays u_change gamma u / |du/dt| (exact).
#include <gtest/gtest.h>

#include <cmath>

#include "sph/integrator/time_step.hpp"

namespace {

using namespace sph;

Particles one_particle(double u, double du, double P, double rho) {
  Particles p(1);
  for (Field f :
       {Field::smoothing_length, Field::signal_velocity, Field::acceleration,
        Field::internal_energy, Field::internal_energy_rate, Field::pressure, Field::density})
    p.require(f);
  p.real(Field::smoothing_length)[0] = 1.0;
  p.real(Field::internal_energy)[0] = u;
  p.real(Field::internal_energy_rate)[0] = du;
  p.real(Field::pressure)[0] = P;
  p.real(Field::density)[0] = rho;
  return p;  // no signal velocity, no acceleration: only the energy criterion applies
}

TEST(EnergyTimeStep, ColdCompressedMaterialAtZeroInternalEnergy) {
  const double P = 4e10, rho = 1e4, div_v = 1e-3;  // Pa, kg/m^3, 1/s
  const Particles p = one_particle(0.0, -(P / rho) * div_v, P, rho);
  integrator::TimeStepCriteria c;
  c.u_floor = 800;  // 1e-3 of a typical mean u in a Mars-mass impact
  const double dt = integrator::particle_time_step(p, 0, c, true);
  EXPECT_NEAR(dt, c.u_change * (P / rho + c.u_floor) / ((P / rho) * div_v), 1e-12 * dt);
  EXPECT_GT(dt, 0.99 * c.u_change / div_v);  // the volume-change scale, 250 s here
}

TEST(EnergyTimeStep, IdealGasScaleIsGammaU) {
  const double gamma = 5.0 / 3.0, rho = 2.0, u = 3.0, du = -0.5;
  const Particles p = one_particle(u, du, (gamma - 1) * rho * u, rho);
  integrator::TimeStepCriteria c;
  const double dt = integrator::particle_time_step(p, 0, c, true);
  EXPECT_NEAR(dt, c.u_change * gamma * u / -du, 1e-12 * dt);
}

TEST(EnergyTimeStep, HeatingSetsNoLimit) {
  const Particles p = one_particle(1.0, +5.0, 1.0, 1.0);
  EXPECT_TRUE(std::isinf(integrator::particle_time_step(p, 0, {}, true)));
}

}  // namespace

namespace {

TEST(DensityTimeStep, ContinuityDensityChangesByAtMostUChangePerStep) {
  // d rho/dt = -rho div v: the criterion is u_change rho / |d rho/dt| = u_change / |div v|,
  // compression or expansion alike; without the continuity density it does not apply.
  for (const double rate : {-3e3, 5e2}) {
    sph::Particles p = one_particle(1.0, 0.0, 0.0, 1.5);
    p.require(sph::Field::density_rate);
    p.real(sph::Field::density_rate)[0] = rate;
    sph::integrator::TimeStepCriteria c;
    EXPECT_TRUE(std::isinf(sph::integrator::particle_criteria(p, 0, c, true).density));
    c.continuity = true;
    const double dt = sph::integrator::particle_criteria(p, 0, c, true).density;
    EXPECT_NEAR(dt, 0.25 * 1.5 / std::abs(rate), 1e-15 * dt);
    EXPECT_EQ(sph::integrator::particle_time_step(p, 0, c, true), dt);
  }
}

}  // namespace
