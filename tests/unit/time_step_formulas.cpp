// The three time-step criteria of sph/integrator/time_step.hpp against values worked out by
// hand (the formulas as ARCHITECTURE.md's step recipe states them), so that a factor or a power
// wrong in any of them fails here and not only as a slower or unstable run:
//   CFL:          dt = 2 cfl H / v_sig, H = gamma_K h          (SWIFT's form)
//   acceleration: dt = accel_factor sqrt(h / |a|)               (Monaghan 1992, sec. 10)
//   energy:       dt = u_change (max(u, 0) + max(P, 0)/rho + u_floor) / |du/dt|, only where
//                 u falls.
// Each particle holds one criterion's input; the others' are zero, so they do not apply.
// Tolerance 1e-15 absolute on steps of 0.008-0.6: the hand values are exact decimals (or
// sqrt(0.1) to 17 digits) and each formula is a handful of rounded operations (~1e-16).
#include <gtest/gtest.h>

#include <cmath>

#include "sph/integrator/time_step.hpp"

namespace {

using namespace sph;

struct Inputs {
  double h = 1, v_sig = 0, a[3] = {0, 0, 0}, u = 0, du = 0, P = 0, rho = 1;
};

Particles particle(const Inputs& in) {
  Particles p(1);
  for (Field f :
       {Field::smoothing_length, Field::signal_velocity, Field::acceleration,
        Field::internal_energy, Field::internal_energy_rate, Field::pressure, Field::density})
    p.require(f);
  p.real(Field::smoothing_length)[0] = in.h;
  p.real(Field::signal_velocity)[0] = in.v_sig;
  for (int c = 0; c < 3; ++c) p.vec(Field::acceleration)[c][0] = in.a[c];
  p.real(Field::internal_energy)[0] = in.u;
  p.real(Field::internal_energy_rate)[0] = in.du;
  p.real(Field::pressure)[0] = in.P;
  p.real(Field::density)[0] = in.rho;
  return p;
}

constexpr double kTol = 1e-15;

TEST(TimeStepFormulas, CflIsTwiceCflTimesSupportOverSignalSpeed) {
  // h = 0.3, v_sig = 2, cfl 0.2, Wendland C2's gamma_K = 1.936492 (the default):
  // 2 * 0.2 * 1.936492 * 0.3 / 2 = 0.11618952.
  Inputs in;
  in.h = 0.3;
  in.v_sig = 2.0;
  const Particles p = particle(in);
  integrator::TimeStepCriteria c;
  ASSERT_EQ(c.cfl, 0.2);
  ASSERT_EQ(c.kernel_gamma, 1.936492);
  const integrator::CriterionSteps d = integrator::particle_criteria(p, 0, c, true);
  EXPECT_NEAR(d.cfl, 0.11618952, kTol);
  EXPECT_TRUE(std::isinf(d.acceleration));
  EXPECT_TRUE(std::isinf(d.energy));
  // Linear in cfl and in gamma_K: cfl 0.3 with the cubic spline's 1.825742 gives
  // 2 * 0.3 * 1.825742 * 0.3 / 2 = 0.16431678.
  c.cfl = 0.3;
  c.kernel_gamma = 1.825742;
  EXPECT_NEAR(integrator::particle_criteria(p, 0, c, true).cfl, 0.16431678, kTol);
}

TEST(TimeStepFormulas, AccelerationIsFactorTimesRootOfHOverA) {
  // h = 0.5, a = (3, 0, -4): |a| = 5, 0.25 sqrt(0.5 / 5) = 0.25 sqrt(0.1) = 0.0790569415042...
  Inputs in;
  in.h = 0.5;
  in.a[0] = 3;
  in.a[2] = -4;
  const Particles p = particle(in);
  integrator::TimeStepCriteria c;
  ASSERT_EQ(c.accel_factor, 0.25);
  const integrator::CriterionSteps d = integrator::particle_criteria(p, 0, c, true);
  EXPECT_NEAR(d.acceleration, 0.07905694150420949, kTol);
  EXPECT_TRUE(std::isinf(d.cfl));
  EXPECT_TRUE(std::isinf(d.energy));
  // The factor enters linearly: 0.4 sqrt(0.1) = 0.12649110640673518.
  c.accel_factor = 0.4;
  EXPECT_NEAR(integrator::particle_criteria(p, 0, c, true).acceleration, 0.12649110640673518, kTol);
}

TEST(TimeStepFormulas, EnergyUsesUPlusPOverRhoPlusFloor) {
  // u = 2, P = 3, rho = 1.5 (P/rho = 2), u_floor 0.5, du/dt = -1.8:
  // 0.25 * (2 + 2 + 0.5) / 1.8 = 0.625.
  Inputs in;
  in.u = 2;
  in.P = 3;
  in.rho = 1.5;
  in.du = -1.8;
  integrator::TimeStepCriteria c;
  ASSERT_EQ(c.u_change, 0.25);
  c.u_floor = 0.5;
  EXPECT_NEAR(integrator::particle_criteria(particle(in), 0, c, true).energy, 0.625, kTol);
  // Tension (P < 0) counts as zero: 0.25 * (2 + 0 + 0.5) / 1.8 = 0.3472222...
  in.P = -3;
  EXPECT_NEAR(integrator::particle_criteria(particle(in), 0, c, true).energy, 0.25 * 2.5 / 1.8,
              kTol);
  // u below 0 (a Tillotson particle below its cold curve) counts as zero, so the scale stays
  // P/rho + u_floor > 0: u = -1, P = 3: 0.25 * (0 + 2 + 0.5) / 1.8 (with u itself the step
  // would be 0.25 * 1.5 / 1.8, and negative once u < -(P/rho + u_floor)).
  in.P = 3;
  in.u = -1;
  EXPECT_NEAR(integrator::particle_criteria(particle(in), 0, c, true).energy, 0.25 * 2.5 / 1.8,
              kTol);
  in.u = -10;
  EXPECT_NEAR(integrator::particle_criteria(particle(in), 0, c, true).energy, 0.25 * 2.5 / 1.8,
              kTol);
  in.P = -3;
  in.u = 2;
  // The particle's step is the smallest criterion: add v_sig = 100 with h = 1, whose CFL step
  // 2 * 0.2 * 1.936492 / 100 = 0.00774597 is below 0.347.
  in.v_sig = 100;
  EXPECT_NEAR(integrator::particle_time_step(particle(in), 0, c, true), 0.007745968, kTol);
}

}  // namespace
