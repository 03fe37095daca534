#include "sph/eos/cold_curve.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <string>

#include "sph/core/error.hpp"

namespace sph::eos {

namespace {
struct OdeContext {
  const std::function<double(double, double)>* pressure;
};

// du/dx with x = ln rho: du/drho = P/rho^2  =>  du/dx = P/rho.
int cold_rhs(double x, const double y[], double dydx[], void* params) {
  const auto* ctx = static_cast<const OdeContext*>(params);
  const double rho = std::exp(x);
  dydx[0] = (*ctx->pressure)(rho, y[0]) / rho;
  return std::isfinite(dydx[0]) ? GSL_SUCCESS : GSL_EBADFUNC;
}
}  // namespace

ColdCurve::ColdCurve(const std::function<double(double, double)>& pressure, double rho0,
                     double rho_min, double rho_max, int n) {
  if (!(rho_min > 0 && rho_min < rho0 && rho0 < rho_max && n >= 3))
    throw NumericalError("cold curve: need 0 < rho_min < rho0 < rho_max and n >= 3");
  // rho0 on a grid node: u_cold has a kink there (P = 0 floored below, growing above), which
  // the Hermite interpolation must not straddle.
  const double x_ref = std::log(rho0);
  dx_ = (std::log(rho_max) - std::log(rho_min)) / (n - 1);
  const int i_ref = static_cast<int>(std::lround((x_ref - std::log(rho_min)) / dx_));
  x0_ = x_ref - i_ref * dx_;
  u_.assign(static_cast<std::size_t>(n), 0.0);
  dudx_.assign(static_cast<std::size_t>(n), 0.0);

  OdeContext ctx{&pressure};
  gsl_odeiv2_system sys{cold_rhs, nullptr, 1, &ctx};
  // Relative 1e-12 with an absolute floor of 1e-6 J/kg: far below the interpolation error.
  const double h0 = 1e-3 * dx_;
  auto integrate = [&](int first, int last, int step) {
    gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd,
                                                         step * h0, 1e-6, 1e-12);
    double x = x_ref;
    double y[1] = {0.0};
    for (int i = first; i != last; i += step) {
      const double xi = x0_ + i * dx_;
      const int status = gsl_odeiv2_driver_apply(d, &x, xi, y);
      if (status != GSL_SUCCESS) {
        gsl_odeiv2_driver_free(d);
        throw NumericalError("cold curve: GSL ODE integration failed at rho = " +
                             std::to_string(std::exp(xi)) + " (" + gsl_strerror(status) + ")");
      }
      const auto k = static_cast<std::size_t>(i);
      u_[k] = y[0];
      const double rho = std::exp(xi);
      dudx_[k] = pressure(rho, y[0]) / rho;
    }
    gsl_odeiv2_driver_free(d);
  };
  // The first grid point at or above rho0 upward, the rest downward; both from u(rho0) = 0.
  integrate(i_ref, n, +1);
  integrate(i_ref - 1, -1, -1);
}

double ColdCurve::rho_min() const { return std::exp(x0_); }
double ColdCurve::rho_max() const { return std::exp(x0_ + dx_ * static_cast<double>(u_.size() - 1)); }

double ColdCurve::operator()(double rho) const {
  const double x = std::log(rho);
  const double s = (x - x0_) / dx_;
  const auto n = static_cast<std::ptrdiff_t>(u_.size());
  if (!(s > 0)) return u_.front();  // also rho <= 0 or NaN -> the lowest value
  if (s >= static_cast<double>(n - 1)) return u_.back() + dudx_.back() * (x - x0_ - dx_ * static_cast<double>(n - 1));
  const auto i = static_cast<std::ptrdiff_t>(s);
  const double t = s - static_cast<double>(i);
  const auto k = static_cast<std::size_t>(i);
  // Cubic Hermite basis on [x_i, x_i+1].
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,
               h11 = t3 - t2;
  return h00 * u_[k] + h10 * dx_ * dudx_[k] + h01 * u_[k + 1] + h11 * dx_ * dudx_[k + 1];
}

}  // namespace sph::eos
