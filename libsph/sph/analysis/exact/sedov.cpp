#include "sph/analysis/exact/sedov.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <string>

#include "sph/core/error.hpp"

namespace sph::exact {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_gamma(double g) {
  if (!(g > 1.0 && g < 7.0) || g == 2.0) {
    throw InputError("sedov", "gamma must lie in (1, 7) and differ from 2 (got " +
                                  std::to_string(g) + ")");
  }
}

// Self-similar profile in terms of x = gamma V - 1, which runs from 0 at the centre to
// (g-1)/(g+1) at the shock (V = 2/(g+1)); x keeps full relative precision near the centre
// where V -> 1/gamma. Exponents of L&L eq. 106.14 / Kamm & Timmes eq. 19-23 (j = 3, w = 0).
struct Profile {
  double g, nu1, nu2, nu3, nu4, nu5, x_shock;
  explicit Profile(double gam)
      : g(gam),
        nu1(-(13.0 * g * g - 7.0 * g + 12.0) / ((3.0 * g - 1.0) * (2.0 * g + 1.0))),
        nu2(5.0 * (g - 1.0) / (2.0 * g + 1.0)),
        nu3(3.0 / (2.0 * g + 1.0)),
        nu4(-nu1 / (2.0 - g)),
        nu5(-2.0 / (2.0 - g)),
        x_shock((g - 1.0) / (g + 1.0)) {}

  struct Logs {
    double ln_lambda, ln_rho, ln_p, V;  // r/R, rho/rho0, p/(rho0 Rdot^2), similarity V
  };
  // ln of the scaled variables at ln x (all factors are 1 at the shock).
  Logs at(double ln_x) const {
    const double x = std::exp(ln_x);
    const double V = (1.0 + x) / g;
    const double lnA = std::log(0.5 * (g + 1.0) * V);
    const double lnB = std::log((g + 1.0) / (7.0 - g) * (5.0 - (3.0 * g - 1.0) * V));
    const double lnC = std::log((g + 1.0) / (g - 1.0)) + ln_x;
    const double lnD = std::log((g + 1.0) / (g - 1.0) * (1.0 - V));
    Logs L{};
    L.V = V;
    L.ln_lambda = 0.2 * (-2.0 * lnA + nu1 * lnB + nu2 * lnC);
    // rho/rho0 = (g+1)/(g-1) C^nu3 B^nu4 D^nu5.
    L.ln_rho = std::log((g + 1.0) / (g - 1.0)) + nu3 * lnC + nu4 * lnB + nu5 * lnD;
    // p = rho (Rdot lambda)^2 Z / g with Z = g (g-1) (1-V) V^2 / (2 x)  (energy integral).
    const double lnZ = std::log(g * (g - 1.0) * (1.0 - V) * V * V / 2.0) - ln_x;
    L.ln_p = L.ln_rho + 2.0 * L.ln_lambda + lnZ - std::log(g);
    return L;
  }
  // Inverse of lambda(x) by bisection on ln x (lambda increases monotonically with x, from
  // 0 at x = 0 to 1 at the shock); 200 halvings of [-700, ln x_shock] reach double precision.
  Logs at_lambda(double lambda) const {
    double lo = -700.0, hi = std::log(x_shock);
    if (lambda >= 1.0) return at(hi);
    const double target = std::log(lambda);
    for (int i = 0; i < 200 && hi - lo > 1e-15 * std::abs(hi); ++i) {
      const double mid = 0.5 * (lo + hi);
      if (at(mid).ln_lambda < target) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return at(0.5 * (lo + hi));
  }
};

}  // namespace

double strong_shock_density_jump(double gamma) noexcept { return (gamma + 1.0) / (gamma - 1.0); }

double sedov_xi0(double gamma) {
  check_gamma(gamma);
  Profile prof(gamma);
  // E = 4 pi R^3 rho0 Rdot^2 I with I = Int_0^1 lambda^2 (rho~ (lambda V)^2/2 + p~/(g-1))
  // dlambda (v = Rdot lambda V); Rdot = 2R/(5t) gives E = alpha rho0 R^5/t^2, alpha =
  // (16 pi/25) I, hence xi0 = alpha^(-1/5).
  gsl_function fn;
  fn.function = [](double lambda, void* params) {
    const auto* pr = static_cast<const Profile*>(params);
    if (lambda <= 0.0) return 0.0;
    const Profile::Logs L = pr->at_lambda(lambda);
    const double rho = std::exp(L.ln_rho);
    const double p = std::exp(L.ln_p);
    const double v = lambda * L.V;
    return lambda * lambda * (0.5 * rho * v * v + p / (pr->g - 1.0));
  };
  fn.params = &prof;
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(200);
  double I = 0.0, abserr = 0.0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int status = gsl_integration_qags(&fn, 0.0, 1.0, 0.0, 1e-12, 200, ws, &I, &abserr);
  gsl_set_error_handler(old);
  gsl_integration_workspace_free(ws);
  if (status != GSL_SUCCESS) {
    throw NumericalError("sedov: energy integral did not converge (gamma " +
                         std::to_string(gamma) + ", " + gsl_strerror(status) + ")");
  }
  const double alpha = 16.0 * kPi / 25.0 * I;
  return std::pow(alpha, -0.2);
}

SedovTaylor::SedovTaylor(double gamma, double energy, double rho0)
    : gamma_(gamma), energy_(energy), rho0_(rho0), xi0_(0.0) {
  check_gamma(gamma);
  if (!(energy > 0.0) || !(rho0 > 0.0)) {
    throw InputError("sedov", "energy and rho0 must be positive (E " + std::to_string(energy) +
                                  ", rho0 " + std::to_string(rho0) + ")");
  }
  xi0_ = sedov_xi0(gamma);
}

double SedovTaylor::shock_radius(double t) const {
  if (!(t > 0.0)) throw InputError("sedov", "time must be positive (t " + std::to_string(t) + ")");
  return xi0_ * std::pow(energy_ * t * t / rho0_, 0.2);
}

double SedovTaylor::shock_speed(double t) const { return 0.4 * shock_radius(t) / t; }

SedovState SedovTaylor::post_shock(double t) const {
  const double Rdot = shock_speed(t);
  const double g = gamma_;
  return {rho0_ * strong_shock_density_jump(g), 2.0 * Rdot / (g + 1.0),
          2.0 * rho0_ * Rdot * Rdot / (g + 1.0)};
}

SedovState SedovTaylor::sample(double r, double t) const {
  const double R = shock_radius(t);
  if (r > R) return {rho0_, 0.0, 0.0};
  const double Rdot = shock_speed(t);
  const Profile prof(gamma_);
  const double lambda = r / R;
  // At the centre take x = e^-700: the profile there equals its limit to double precision.
  const Profile::Logs L = lambda > 0.0 ? prof.at_lambda(lambda) : prof.at(-700.0);
  const double rho = lambda > 0.0 ? rho0_ * std::exp(L.ln_rho) : 0.0;
  return {rho, Rdot * lambda * L.V, rho0_ * Rdot * Rdot * std::exp(L.ln_p)};
}

}  // namespace sph::exact
