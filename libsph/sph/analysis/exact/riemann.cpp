#include "sph/analysis/exact/riemann.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sph/core/error.hpp"

namespace sph::exact {

namespace {

double sound_speed(const RiemannState& s, double gamma) { return std::sqrt(gamma * s.p / s.rho); }

// Toro eqs. 4.6-4.7 (f_K) and 4.37 (f_K'): the velocity change across the K wave as a function
// of the star pressure; shock branch for p > p_K, rarefaction branch otherwise.
void pressure_function(double p, const RiemannState& s, double c, double gamma, double& f,
                       double& df) {
  if (p > s.p) {
    const double A = 2.0 / ((gamma + 1.0) * s.rho);
    const double B = (gamma - 1.0) / (gamma + 1.0) * s.p;
    const double root = std::sqrt(A / (p + B));
    f = (p - s.p) * root;
    df = root * (1.0 - 0.5 * (p - s.p) / (B + p));
  } else {
    const double ratio = p / s.p;
    f = 2.0 * c / (gamma - 1.0) * (std::pow(ratio, (gamma - 1.0) / (2.0 * gamma)) - 1.0);
    df = 1.0 / (s.rho * c) * std::pow(ratio, -(gamma + 1.0) / (2.0 * gamma));
  }
}

void check_state(const RiemannState& s, const char* side) {
  if (!(s.rho > 0.0) || !(s.p > 0.0) || !std::isfinite(s.u) || !std::isfinite(s.rho) ||
      !std::isfinite(s.p)) {
    throw InputError("riemann", std::string(side) + " state needs finite rho > 0 and p > 0 (rho " +
                                    std::to_string(s.rho) + ", p " + std::to_string(s.p) + ")");
  }
}

}  // namespace

RiemannSolution solve_riemann(const RiemannState& left, const RiemannState& right,
                              double gamma) {
  check_state(left, "left");
  check_state(right, "right");
  if (!(gamma > 1.0)) {
    throw InputError("riemann", "gamma must exceed 1 (got " + std::to_string(gamma) + ")");
  }
  const double cL = sound_speed(left, gamma);
  const double cR = sound_speed(right, gamma);
  const double du = right.u - left.u;
  // Pressure positivity condition (Toro eq. 4.82): otherwise the waves leave a vacuum.
  if (2.0 * (cL + cR) / (gamma - 1.0) <= du) {
    throw NumericalError("riemann: initial data generate a vacuum (Toro eq. 4.82)");
  }

  // Start from the two-rarefaction pressure (Toro eq. 4.46), exact if both waves are
  // rarefactions and always positive.
  const double z = (gamma - 1.0) / (2.0 * gamma);
  double p = std::pow((cL + cR - 0.5 * (gamma - 1.0) * du) /
                          (cL / std::pow(left.p, z) + cR / std::pow(right.p, z)),
                      1.0 / z);
  int it = 0;
  for (;; ++it) {
    if (it >= 100) {
      throw NumericalError("riemann: Newton iteration for p* did not converge (p = " +
                           std::to_string(p) + ")");
    }
    double fL = 0, dfL = 0, fR = 0, dfR = 0;
    pressure_function(p, left, cL, gamma, fL, dfL);
    pressure_function(p, right, cR, gamma, fR, dfR);
    double p_new = p - (fL + fR + du) / (dfL + dfR);
    if (p_new <= 0.0) p_new = 0.1 * p;  // f is increasing and concave: stay positive
    const double change = std::abs(p_new - p) / (0.5 * (p_new + p));
    p = p_new;
    if (change < 1e-14) break;
  }

  RiemannSolution s{};
  s.left = left;
  s.right = right;
  s.gamma = gamma;
  s.p_star = p;
  s.iterations = it + 1;
  double fL = 0, dfL = 0, fR = 0, dfR = 0;
  pressure_function(p, left, cL, gamma, fL, dfL);
  pressure_function(p, right, cR, gamma, fR, dfR);
  s.u_star = 0.5 * (left.u + right.u) + 0.5 * (fR - fL);  // Toro eq. 4.9

  const double gm = (gamma - 1.0) / (gamma + 1.0);
  // Left wave.
  if (p > left.p) {
    s.left_wave = WaveKind::shock;
    const double r = p / left.p;
    s.rho_star_left = left.rho * (r + gm) / (gm * r + 1.0);  // eq. 4.50
    s.left_head = s.left_tail =
        left.u - cL * std::sqrt((gamma + 1.0) / (2.0 * gamma) * r + z);  // eq. 4.52
  } else {
    s.left_wave = WaveKind::rarefaction;
    s.rho_star_left = left.rho * std::pow(p / left.p, 1.0 / gamma);  // eq. 4.53
    const double c_star = cL * std::pow(p / left.p, z);             // eq. 4.54
    s.left_head = left.u - cL;                                       // eq. 4.55
    s.left_tail = s.u_star - c_star;
  }
  // Right wave.
  if (p > right.p) {
    s.right_wave = WaveKind::shock;
    const double r = p / right.p;
    s.rho_star_right = right.rho * (r + gm) / (gm * r + 1.0);  // eq. 4.57
    s.right_head = s.right_tail =
        right.u + cR * std::sqrt((gamma + 1.0) / (2.0 * gamma) * r + z);  // eq. 4.59
  } else {
    s.right_wave = WaveKind::rarefaction;
    s.rho_star_right = right.rho * std::pow(p / right.p, 1.0 / gamma);  // eq. 4.60
    const double c_star = cR * std::pow(p / right.p, z);               // eq. 4.61
    s.right_head = right.u + cR;                                        // eq. 4.62
    s.right_tail = s.u_star + c_star;
  }
  return s;
}

RiemannState RiemannSolution::sample(double xi) const noexcept {
  const double g = gamma;
  if (xi <= u_star) {
    // Left of the contact.
    if (xi <= left_head) return left;
    if (xi >= left_tail) return {rho_star_left, u_star, p_star};
    // Inside the left fan (Toro eq. 4.56).
    const double cL = std::sqrt(g * left.p / left.rho);
    const double w = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * cL) * (left.u - xi);
    return {left.rho * std::pow(w, 2.0 / (g - 1.0)),
            2.0 / (g + 1.0) * (cL + 0.5 * (g - 1.0) * left.u + xi),
            left.p * std::pow(w, 2.0 * g / (g - 1.0))};
  }
  // Right of the contact.
  if (xi >= right_head) return right;
  if (xi <= right_tail) return {rho_star_right, u_star, p_star};
  // Inside the right fan (Toro eq. 4.63).
  const double cR = std::sqrt(g * right.p / right.rho);
  const double w = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * cR) * (right.u - xi);
  return {right.rho * std::pow(w, 2.0 / (g - 1.0)),
          2.0 / (g + 1.0) * (-cR + 0.5 * (g - 1.0) * right.u + xi),
          right.p * std::pow(w, 2.0 * g / (g - 1.0))};
}

}  // namespace sph::exact
