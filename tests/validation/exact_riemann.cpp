// Exact Riemann solver (sph/analysis/exact/riemann) against the Sod (1978) shock-tube values of
// VALIDATION.md (Toro's exact solver), for gamma 1.4 and 5/3, and self-consistency checks.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/analysis/exact/riemann.hpp"
#include "sph/core/error.hpp"

namespace {

using sph::exact::RiemannSolution;
using sph::exact::RiemannState;
using sph::exact::WaveKind;

const RiemannState kSodLeft{1.0, 0.0, 1.0};
const RiemannState kSodRight{0.125, 0.0, 0.1};
constexpr double kT = 0.2;

struct SodReference {
  double gamma, p_star, u_star, rho_star_l, rho_star_r, shock_speed, head, tail, contact, shock;
};

void check_sod(const SodReference& ref) {
  const RiemannSolution s = sph::exact::solve_riemann(kSodLeft, kSodRight, ref.gamma);
  // VALIDATION.md gives 5 decimals for the star state and shock speed (tolerance half a unit
  // in the last digit, 5e-6) and 4 decimals for the positions at t = 0.2 (5e-5).
  EXPECT_NEAR(s.p_star, ref.p_star, 5e-6);
  EXPECT_NEAR(s.u_star, ref.u_star, 5e-6);
  EXPECT_NEAR(s.rho_star_left, ref.rho_star_l, 5e-6);
  EXPECT_NEAR(s.rho_star_right, ref.rho_star_r, 5e-6);
  EXPECT_EQ(s.left_wave, WaveKind::rarefaction);
  EXPECT_EQ(s.right_wave, WaveKind::shock);
  EXPECT_NEAR(s.right_head, ref.shock_speed, 5e-6);
  EXPECT_NEAR(s.left_head * kT, ref.head, 5e-5);
  EXPECT_NEAR(s.left_tail * kT, ref.tail, 5e-5);
  EXPECT_NEAR(s.contact_speed() * kT, ref.contact, 5e-5);
  EXPECT_NEAR(s.right_head * kT, ref.shock, 5e-5);
  EXPECT_LT(s.iterations, 20);

  // Sampling: the four constant regions.
  auto at = [&](double x) { return s.sample(x / kT); };
  EXPECT_DOUBLE_EQ(at(-0.4).rho, 1.0);
  EXPECT_DOUBLE_EQ(at(0.45).p, 0.1);
  EXPECT_DOUBLE_EQ(at(0.5 * (ref.tail + ref.contact)).rho, s.rho_star_left);
  EXPECT_DOUBLE_EQ(at(0.5 * (ref.contact + ref.shock)).rho, s.rho_star_right);
  EXPECT_DOUBLE_EQ(at(0.5 * (ref.contact + ref.shock)).u, s.u_star);
  // The fan is continuous at both edges (1e-12: the closed forms meet exactly) and
  // isentropic: p/rho^gamma is the left state's throughout (1e-12 relative).
  const RiemannState head = s.sample(s.left_head + 1e-13);
  const RiemannState tail = s.sample(s.left_tail - 1e-13);
  EXPECT_NEAR(head.rho, 1.0, 1e-12);
  EXPECT_NEAR(tail.rho, s.rho_star_left, 1e-12);
  EXPECT_NEAR(tail.u, s.u_star, 1e-12);
  EXPECT_NEAR(tail.p, s.p_star, 1e-12);
  for (double f = 0.0; f <= 1.0; f += 0.1) {
    const double xi = s.left_head + f * (s.left_tail - s.left_head);
    const RiemannState q = s.sample(xi);
    EXPECT_NEAR(q.p / std::pow(q.rho, ref.gamma), 1.0, 1e-12) << "xi=" << xi;
    // Inside a left fan the characteristic u - c passes through the point: u - c = xi.
    EXPECT_NEAR(q.u - std::sqrt(ref.gamma * q.p / q.rho), xi, 1e-12) << "xi=" << xi;
  }
}

TEST(ExactRiemann, SodGamma14) {
  check_sod({1.4, 0.30313, 0.92745, 0.42632, 0.26557, 1.75216, -0.2366, -0.0141, 0.1855,
             0.3504});
}

TEST(ExactRiemann, SodGamma53) {
  check_sod({5.0 / 3.0, 0.29395, 0.84119, 0.47969, 0.22981, 1.84447, -0.2582, -0.0339, 0.1682,
             0.3689});
}

TEST(ExactRiemann, ShockSatisfiesRankineHugoniot) {
  // Mass and momentum flux through the right shock are continuous (1e-12 relative).
  const double g = 1.4;
  const RiemannSolution s = sph::exact::solve_riemann(kSodLeft, kSodRight, g);
  const double S = s.right_head;
  const double m_pre = kSodRight.rho * (kSodRight.u - S);
  const double m_post = s.rho_star_right * (s.u_star - S);
  EXPECT_NEAR(m_post / m_pre, 1.0, 1e-12);
  const double P_pre = kSodRight.rho * std::pow(kSodRight.u - S, 2) + kSodRight.p;
  const double P_post = s.rho_star_right * std::pow(s.u_star - S, 2) + s.p_star;
  EXPECT_NEAR(P_post / P_pre, 1.0, 1e-12);
}

TEST(ExactRiemann, TwoShocksAndTwoRarefactionsAndSymmetry) {
  // Toro's test 5-like collision (two shocks) and test 2-like (two rarefactions, Toro
  // Table 4.2: p* = 0.00189, u* = 0 for (1, -2, 0.4 | 1, 2, 0.4), gamma 1.4; 5e-6).
  const auto two_rar = sph::exact::solve_riemann({1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 1.4);
  EXPECT_EQ(two_rar.left_wave, WaveKind::rarefaction);
  EXPECT_EQ(two_rar.right_wave, WaveKind::rarefaction);
  EXPECT_NEAR(two_rar.p_star, 0.00189, 5e-6);
  EXPECT_NEAR(two_rar.u_star, 0.0, 1e-14);
  const auto two_shock = sph::exact::solve_riemann({1.0, 1.0, 1.0}, {1.0, -1.0, 1.0}, 1.4);
  EXPECT_EQ(two_shock.left_wave, WaveKind::shock);
  EXPECT_EQ(two_shock.right_wave, WaveKind::shock);
  EXPECT_NEAR(two_shock.u_star, 0.0, 1e-14);
  EXPECT_NEAR(two_shock.right_head, -two_shock.left_head, 1e-14);
  // Toro Table 4.2, test 3 (1, 0, 1000 | 1, 0, 0.01): p* = 460.894, u* = 19.5975.
  const auto strong = sph::exact::solve_riemann({1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 1.4);
  EXPECT_NEAR(strong.p_star, 460.894, 5e-4);
  EXPECT_NEAR(strong.u_star, 19.5975, 5e-5);
}

TEST(ExactRiemann, RejectsBadInputAndVacuum) {
  EXPECT_THROW(sph::exact::solve_riemann({0.0, 0.0, 1.0}, kSodRight, 1.4), sph::InputError);
  EXPECT_THROW(sph::exact::solve_riemann(kSodLeft, kSodRight, 1.0), sph::InputError);
  EXPECT_THROW(sph::exact::solve_riemann({1.0, -10.0, 0.4}, {1.0, 10.0, 0.4}, 1.4),
               sph::NumericalError);
}

}  // namespace
