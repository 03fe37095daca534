#pragma once
// The cold curve u_cold(rho) of an equation of state P(rho, u): the T = 0 isentrope, from
// du/drho = P(rho, u)/rho^2 starting at u_cold(rho0) = 0 (the first law at T = 0; VALIDATION.md,
// Tillotson temperature: u = u_cold(rho) + c_v T). Integrated once per material with GSL's
// rk8pd on a uniform grid in x = ln rho, stored with its slope du/dx = P/rho, and evaluated by
// cubic Hermite interpolation (fourth order in the grid step) in the hot path.
#include <functional>
#include <vector>

namespace sph::eos {

class ColdCurve {
 public:
  ColdCurve() = default;
  /// Integrate du/dx = pressure(rho, u)/rho (x = ln rho) from u(rho0) = 0 over
  /// [rho_min, rho_max] on n grid points. Throws NumericalError if the integrator fails.
  ColdCurve(const std::function<double(double rho, double u)>& pressure, double rho0,
            double rho_min, double rho_max, int n);

  /// u_cold(rho). Below the grid: the value at rho_min (the floored cold pressure makes the
  /// curve flat there in practice); above: linear extrapolation in ln rho with the end slope.
  double operator()(double rho) const;

  bool empty() const { return u_.empty(); }
  double rho_min() const;
  double rho_max() const;

 private:
  double x0_ = 0, dx_ = 1;
  std::vector<double> u_, dudx_;
};

}  // namespace sph::eos
