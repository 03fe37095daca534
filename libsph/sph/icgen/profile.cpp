// Hydrostatic layered profiles: the method.
//
// Direction: inward from the surface. The boundary conditions that are known (P_s, T_s) sit
// at the surface, and every thermal profile is anchored at its layer's top (WoMa's power=A
// fixes K there; an adiabat starts there), so integrating inward meets each anchor before the
// layer it anchors. Integrating outward would make the central P and T extra unknowns and
// turn the problem into a multi-dimensional shooting one.
//
// State (r independent): y = (m/M, ln P, ln T, I/(M R^2)),
//   dm/dr = 4 pi r^2 rho, d ln P/dr = -G m rho / (r^2 P), dI/dr = -(8 pi / 3) rho r^4 (I of
//   the shells outside r, so that it grows inward),
//   d ln T/dr = (dT/dP)_s dP/dr / T on adiabatic layers, 0 otherwise (isothermal and power-law
//   temperatures are algebraic in rho). ln P and ln T keep the relative error uniform over
//   the ~6 decades between the surface and the centre.
// Steps: gsl_odeiv2 rk8pd (Prince & Dormand 1981) with y-error control. Layer boundaries are
// events m = M_below(k): when a step crosses one, the step is redone from its start with m
// as the independent variable up to exactly M_below(k) (Henon 1982, Physica D 5, 412: event
// location by exchanging the independent variable), so the boundary is hit to ODE accuracy
// with no iteration.
// Centre: dP/dr ~ -G m(0) rho / r^2 is singular unless m(0) = 0, so the integration stops at
// r_c = 1e-4 R and the mass left for r < r_c is extrapolated with the uniform-core series
// m(r) = (4 pi / 3) rho_c r^3 + O(r^5) (Chandrasekhar 1939, ch. IV, eq. 72 for n-polytropes,
// the same for any regular centre): residual = [m(r_c) - (4 pi/3) rho(r_c) r_c^3] / M, an
// O((r_c/R)^5) ~ 1e-20 approximation. If m reaches 0 above r_c the residual is
// -(4 pi/3) rho r_0^3 / M, which joins the first form continuously at r_0 = r_c.
// Unknown: R (mass given) or M (radius given), bracketed from the uncompressed body and then
// found by GSL's Brent solver (Brent 1973) until the bracket is 1e-4 of the tolerance wide;
// the achieved |m(0)|/M is measured and checked against the tolerance.
#include "sph/icgen/profile.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/icgen/profile_check.hpp"
#include "sph/icgen/profile_layer.hpp"

namespace sph::icgen {
namespace {

constexpr double pi = constants::pi;
constexpr double ode_rel = 1e-10;
constexpr double ode_abs = 1e-12;
/// Where the inward integration stops, as a fraction of the radius (see the header note).
constexpr double centre_fraction = 1e-4;
/// Give up on a trial (R, M) when the pressure passes this many P_s + G M^2 / R^4 with mass still
/// inside: that is the 1/r blow-up of dP/dr = -G m(0) rho / r^2 near an overfull centre, and
/// the residual is then surely > 0. Hydrostatic bodies have P_c = (3/8pi) G M^2/R^4 (uniform)
/// to 11 G M^2/R^4 (n = 3 polytrope; Chandrasekhar 1939, table 4), far below; the cap keeps
/// absurd pressures away from the EOS.
constexpr double hopeless_pressure = 1e4;
constexpr long max_steps = 2000000;

constexpr int NY = 4;
using State = std::array<double, NY>;
enum : int { iM = 0, iLnP = 1, iLnT = 2, iI = 3 };

class Sweep;

struct OdeParams {
  Sweep* sweep;
  const LayerRelation* ctx;
};

/// One inward integration for a trial (R, M).
class Sweep {
 public:
  Sweep(const ProfileSpec& spec, double R, double M) : spec_(spec), R_(R), M_(M) {
    G_ = spec.gravitational_constant;
  }

  /// Residual m(0)/M (see the header note); fills `out` when asked.
  double run(Profile* out);

  std::exception_ptr error;

  /// dy/dr.
  int derivs_r(const LayerRelation& ctx, double r, const double y[], double f[]) {
    try {
      const double m = y[iM] * M_;
      const double P = std::exp(y[iLnP]);
      double rho = 0, T = 0;
      ctx.local(P, std::exp(y[iLnT]), rho, T);
      const double dPdr = -G_ * m * rho / (r * r);
      f[iM] = 4.0 * pi * r * r * rho / M_;
      f[iLnP] = dPdr / P;
      f[iLnT] = ctx.layer->thermal.kind == ThermalKind::adiabatic
                    ? ctx.layer->eos.adiabatic_dT_dP(P, T) * dPdr / T
                    : 0.0;
      f[iI] = -(8.0 * pi / 3.0) * rho * r * r * r * r / (M_ * R_ * R_);
      for (int i = 0; i < NY; ++i)
        if (!std::isfinite(f[i])) return GSL_FAILURE;
      return GSL_SUCCESS;
    } catch (...) {
      // A trial step that leaves the EOS's domain (an RK stage can overshoot): GSL halves
      // the step on any status but GSL_EBADFUNC. The error is kept for the message in case
      // the integration fails for good.
      error = std::current_exception();
      return GSL_FAILURE;
    }
  }

 private:
  struct LayerEnd {
    double r;
    State y;
    bool reached_bottom;  ///< m reached the layer's bottom mass (else stopped at r_c)
    bool hopeless;        ///< stopped early: far too much mass left (residual > 0)
  };

  LayerEnd integrate_layer(const LayerRelation& ctx, double r_top, const State& y_top,
                           double m_bottom, double r_stop);
  State henon_to_mass(const LayerRelation& ctx, double r0, const State& y0, double m_target,
                      double& r_out);
  void rethrow(int status, const char* what, double r) {
    if (error) std::rethrow_exception(error);
    throw NumericalError(std::string("profile: ") + what + " failed (GSL status " +
                         std::to_string(status) + ") at r = " + format_number(r) + " m for R = " +
                         format_number(R_) + " m, M = " + format_number(M_) + " kg");
  }
  LayerRelation make_context(std::size_t k, double r_top, double P_top, double T_top) const {
    const LayerRelation ctx = LayerRelation::anchored(spec_.layers[k], P_top, T_top);
    if (ctx.layer->thermal.kind == ThermalKind::power_law)
      refuse_vapour_anchor(k, r_top, P_top, T_top, ctx.rho_top, ctx.K);
    return ctx;
  }
  /// A power law anchored on the vapour branch (top density below 10% of the reference, as
  /// profile_check.hpp warns) holds no condensed layer: T = K rho^a would reach the vapour's
  /// temperature times (rho_ref / rho_top)^a at the reference density. Refused with what to
  /// change, instead of a body that swells to ten times its size or a root that fails.
  void refuse_vapour_anchor(std::size_t k, double r_top, double P_top, double T_top, double rho_top,
                            double K) const {
    const LayerEos& eos = spec_.layers[k].eos;
    const double rho_ref = eos.reference_density, a = spec_.layers[k].thermal.exponent;
    if (!on_vapour_branch(rho_top, rho_ref) || !(a > 0)) return;
    // The outer layer's top is the surface, whatever the radius; an inner top moves with the
    // trial radius, so its radius is named as a trial's.
    const std::string where =
        k + 1 == spec_.layers.size()
            ? "the surface ("
            : "the layer's top (r = " + format_number(r_top) + " m in a trial body, ";
    throw InputError(
        "layer " + std::to_string(k + 1) + " (" + eos.name + ")",
        "power=" + format_number(a) + " cannot hold: at " + where + "P = " + format_number(P_top) +
            " Pa, T = " + format_number(T_top) + " K) the EOS gives the vapour density " +
            format_number(rho_top) + " kg/m^3, so T = K rho^" + format_number(a) +
            " anchored there reaches " + format_number(K * std::pow(rho_ref, a)) +
            " K at the reference density " + format_number(rho_ref) +
            " kg/m^3; lower the surface temperature, raise the surface pressure, or give this "
            "layer its own profile (" +
            eos.name + ":FRACTION:isothermal or :adiabatic)");
  }
  void sample_layer(const LayerRelation& ctx, double r_top, const State& y_top, double r_bottom,
                    const State& y_bottom, bool innermost, std::size_t k, Profile& out);
  ProfilePoint point(const LayerRelation& ctx, double r, const State& y, std::size_t k) const {
    ProfilePoint p;
    p.r = r;
    p.m = y[iM] * M_;
    p.P = std::exp(y[iLnP]);
    ctx.local(p.P, std::exp(y[iLnT]), p.rho, p.T);
    p.u = ctx.layer->eos.internal_energy(p.rho, p.T);
    p.material_id = ctx.layer->eos.material_id;
    p.layer = static_cast<int>(k);
    return p;
  }

  const ProfileSpec& spec_;
  double R_, M_, G_ = 0;
};

int rhs_r(double r, const double y[], double f[], void* params) {
  auto* p = static_cast<OdeParams*>(params);
  return p->sweep->derivs_r(*p->ctx, r, y, f);
}

/// Henon's exchange: with m the independent variable, dz/dm = (dy/dr) / (dm/dr) and
/// dr/dm = 1 / (dm/dr); z = (r/R, ln P, ln T, I) and the independent variable is m/M.
struct HenonParams {
  OdeParams ode;
  double R;
};
int rhs_m(double mu, const double z[], double f[], void* params) {
  auto* p = static_cast<HenonParams*>(params);
  const double r = z[0] * p->R;
  double y[NY] = {mu, z[1], z[2], z[3]};
  double dy[NY];
  const int status = p->ode.sweep->derivs_r(*p->ode.ctx, r, y, dy);
  if (status != GSL_SUCCESS) return status;
  if (!(dy[iM] > 0)) return GSL_FAILURE;
  f[0] = 1.0 / (dy[iM] * p->R);
  f[1] = dy[iLnP] / dy[iM];
  f[2] = dy[iLnT] / dy[iM];
  f[3] = dy[iI] / dy[iM];
  return GSL_SUCCESS;
}

struct StepperDeleter {
  void operator()(gsl_odeiv2_step* s) const { gsl_odeiv2_step_free(s); }
  void operator()(gsl_odeiv2_control* c) const { gsl_odeiv2_control_free(c); }
  void operator()(gsl_odeiv2_evolve* e) const { gsl_odeiv2_evolve_free(e); }
  void operator()(gsl_odeiv2_driver* d) const { gsl_odeiv2_driver_free(d); }
};

State Sweep::henon_to_mass(const LayerRelation& ctx, double r0, const State& y0, double m_target,
                           double& r_out) {
  HenonParams hp{{this, &ctx}, R_};
  gsl_odeiv2_system sys{rhs_m, nullptr, NY, &hp};
  const double dmu = m_target - y0[iM];
  std::unique_ptr<gsl_odeiv2_driver, StepperDeleter> d(
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, dmu / 16.0, ode_abs, ode_rel));
  double mu = y0[iM];
  double z[NY] = {r0 / R_, y0[iLnP], y0[iLnT], y0[iI]};
  error = nullptr;
  const int status = gsl_odeiv2_driver_apply(d.get(), &mu, m_target, z);
  if (status != GSL_SUCCESS) rethrow(status, "boundary location", r0);
  r_out = z[0] * R_;
  return {m_target, z[1], z[2], z[3]};
}

Sweep::LayerEnd Sweep::integrate_layer(const LayerRelation& ctx, double r_top, const State& y_top,
                                       double m_bottom, double r_stop) {
  OdeParams op{this, &ctx};
  gsl_odeiv2_system sys{rhs_r, nullptr, NY, &op};
  std::unique_ptr<gsl_odeiv2_step, StepperDeleter> step(
      gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, NY));
  std::unique_ptr<gsl_odeiv2_control, StepperDeleter> control(
      gsl_odeiv2_control_y_new(ode_abs, ode_rel));
  std::unique_ptr<gsl_odeiv2_evolve, StepperDeleter> evolve(gsl_odeiv2_evolve_alloc(NY));
  double r = r_top;
  State y = y_top;
  double h = -1e-4 * R_;
  for (long n = 0; r > r_stop; ++n) {
    if (n > max_steps) rethrow(GSL_EMAXITER, "integration (too many steps)", r);
    const double r_prev = r;
    const State y_prev = y;
    error = nullptr;  // keep only the error of the last failure for the message
    const int status = gsl_odeiv2_evolve_apply(evolve.get(), control.get(), step.get(), &sys, &r,
                                               r_stop, &h, y.data());
    if (status != GSL_SUCCESS) rethrow(status, "integration", r);
    ctx.accept(std::exp(y[iLnP]), std::exp(y[iLnT]));
    if (y[iM] <= m_bottom) {
      double r_b = 0;
      const State y_b = henon_to_mass(ctx, r_prev, y_prev, m_bottom, r_b);
      return {r_b, y_b, true, false};
    }
    // Far too much mass left for the space inside r: stop, the residual is surely > 0.
    if (std::exp(y[iLnP]) >
        hopeless_pressure * (spec_.surface_pressure + G_ * M_ * M_ / (R_ * R_ * R_ * R_)))
      return {r, y, false, true};
  }
  return {r, y, false, false};
}

void Sweep::sample_layer(const LayerRelation& ctx, double r_top, const State& y_top,
                         double r_bottom, const State& y_bottom, bool innermost, std::size_t k,
                         Profile& out) {
  // Uniform in r within a layer; intervals in proportion to the mean of the layer's share of
  // the radius and of the mass (so that a thick, light atmosphere does not starve the core of
  // rows), an even number (Simpson's rule applies layer by layer), at least 16.
  const double r_end = innermost ? 0.0 : r_bottom;
  const double share = 0.5 * (r_top - r_end) / R_ + 0.5 * spec_.layers[k].mass_fraction;
  int n = static_cast<int>(std::lround(spec_.rows * share));
  n = std::max(16, n + (n % 2));
  ctx.rho_hint = ctx.rho_top;  // the integration starts again from the layer's top
  out.points.push_back(point(ctx, r_top, y_top, k));
  OdeParams op{this, &ctx};
  gsl_odeiv2_system sys{rhs_r, nullptr, NY, &op};
  std::unique_ptr<gsl_odeiv2_driver, StepperDeleter> d(
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, -1e-4 * R_, ode_abs, ode_rel));
  double r = r_top;
  State y = y_top;
  for (int j = 1; j < n; ++j) {
    const double rj = r_top - (r_top - r_end) * j / n;
    if (rj <= r_bottom) break;
    error = nullptr;
    const int status = gsl_odeiv2_driver_apply(d.get(), &r, rj, y.data());
    if (status != GSL_SUCCESS) rethrow(status, "sampling", r);
    ctx.accept(std::exp(y[iLnP]), std::exp(y[iLnT]));
    out.points.push_back(point(ctx, rj, y, k));
  }
  if (!innermost) {
    out.points.push_back(point(ctx, r_bottom, y_bottom, k));
    return;
  }
  // The centre from the last state by the regular-centre series
  // P(r) = P_c - (2 pi / 3) G rho_c^2 r^2 + O(r^4) (Chandrasekhar 1939, ch. IV).
  ProfilePoint b = point(ctx, r_bottom, y_bottom, k);
  const double dP = (2.0 * pi / 3.0) * G_ * b.rho * b.rho * r_bottom * r_bottom;
  State yc = y_bottom;
  yc[iM] = 0.0;
  yc[iLnP] = std::log(b.P + dP);
  if (ctx.layer->thermal.kind == ThermalKind::adiabatic)
    yc[iLnT] = std::log(b.T + ctx.layer->eos.adiabatic_dT_dP(b.P, b.T) * dP);
  out.points.push_back(point(ctx, 0.0, yc, k));
}

double Sweep::run(Profile* out) {
  const std::size_t n_layers = spec_.layers.size();
  std::vector<double> m_below(n_layers, 0.0);  // enclosed mass at each layer's bottom, / M
  for (std::size_t k = 1; k < n_layers; ++k)
    m_below[k] = m_below[k - 1] + spec_.layers[k - 1].mass_fraction;
  const double r_c = centre_fraction * R_;
  double r = R_;
  State y{1.0, std::log(spec_.surface_pressure), std::log(spec_.surface_temperature), 0.0};
  double T_actual = spec_.surface_temperature;
  if (out) {
    out->layer_radii.assign(n_layers, 0.0);
    out->P_boundaries.assign(n_layers, 0.0);
    out->T_boundaries.assign(n_layers, 0.0);
    out->material_ids.assign(n_layers, 0);
  }
  for (std::size_t kk = n_layers; kk-- > 0;) {
    const double P_top = std::exp(y[iLnP]);
    const LayerRelation ctx = make_context(kk, r, P_top, T_actual);
    y[iLnT] = std::log(T_actual);
    if (out) {
      out->layer_radii[kk] = r;
      out->P_boundaries[kk] = P_top;
      out->T_boundaries[kk] = T_actual;
      out->material_ids[kk] = spec_.layers[kk].eos.material_id;
    }
    const double m_bottom = kk == 0 ? 0.0 : m_below[kk];
    const LayerEnd end = integrate_layer(ctx, r, y, m_bottom, r_c);
    double rho_b = 0;
    ctx.local(std::exp(end.y[iLnP]), std::exp(end.y[iLnT]), rho_b, T_actual);
    if (out) {
      if (!(end.reached_bottom || kk == 0) || end.hopeless)
        throw NumericalError("profile: final integration did not reach layer " +
                             std::to_string(kk) + "'s bottom");
      sample_layer(ctx, r, y, end.r, end.y, kk == 0, kk, *out);
      if (kk == 0) {
        out->moment_of_inertia_factor =
            end.y[iI] + (8.0 * pi / 15.0) * rho_b * std::pow(end.r, 5) / (M_ * R_ * R_);
      }
    }
    const double rb3 = end.r * end.r * end.r;
    if (!end.reached_bottom) return end.y[iM] - (4.0 * pi / 3.0) * rho_b * rb3 / M_;
    if (kk == 0) return -(4.0 * pi / 3.0) * rho_b * rb3 / M_;
    r = end.r;
    y = end.y;
  }
  return 0.0;  // not reached: the innermost layer always returns
}

void check_spec(const ProfileSpec& spec) {
  if (spec.layers.empty()) throw InputError("profile", "no layers");
  double sum = 0;
  for (std::size_t k = 0; k < spec.layers.size(); ++k) {
    const auto& l = spec.layers[k];
    const std::string where = "layer " + std::to_string(k + 1) + " (" + l.eos.name + ")";
    if (!(l.mass_fraction > 0) || !(l.mass_fraction <= 1))
      throw InputError(where,
                       "mass fraction " + format_number(l.mass_fraction) + " is not in (0, 1]");
    if (!l.eos.density || !l.eos.internal_energy)
      throw InputError(where, "material has no density(P, T) or internal_energy(rho, T)");
    if (l.thermal.kind == ThermalKind::adiabatic && !l.eos.adiabatic_dT_dP)
      throw InputError(where, "material offers no adiabat (thermal profile 'adiabatic')");
    sum += l.mass_fraction;
  }
  if (std::abs(sum - 1.0) > 1e-9)
    throw InputError("layers", "mass fractions sum to " + format_number(sum) + ", not 1");
  if (spec.mass.has_value() == spec.radius.has_value())
    throw InputError("profile", "give exactly one of mass and radius");
  if (spec.mass && !(*spec.mass > 0 && std::isfinite(*spec.mass)))
    throw InputError("mass", "must be positive and finite, got " + format_number(*spec.mass));
  if (spec.radius && !(*spec.radius > 0 && std::isfinite(*spec.radius)))
    throw InputError("radius", "must be positive and finite, got " + format_number(*spec.radius));
  if (!(spec.surface_pressure > 0 && std::isfinite(spec.surface_pressure)))
    throw InputError("surface pressure", "must be positive (the profile integrates ln P), got " +
                                             format_number(spec.surface_pressure));
  if (!(spec.surface_temperature > 0 && std::isfinite(spec.surface_temperature)))
    throw InputError("surface temperature",
                     "must be positive, got " + format_number(spec.surface_temperature));
  if (!(spec.tolerance >= 1e-12 && spec.tolerance <= 1e-2))
    throw InputError("tolerance", "must be in [1e-12, 1e-2], got " + format_number(spec.tolerance));
  if (spec.rows < 16 || spec.rows > 10000000)
    throw InputError("rows", "must be in [16, 1e7], got " + std::to_string(spec.rows));
}

/// Restores GSL's error handler on scope exit (GSL aborts by default; errors are statuses
/// here and become NumericalError).
struct GslHandlerOff {
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  ~GslHandlerOff() { gsl_set_error_handler(old); }
};

struct RootParams {
  std::function<double(double)> f;
  std::exception_ptr error;
};
double root_callback(double x, void* params) {
  auto* p = static_cast<RootParams*>(params);
  try {
    return p->f(x);
  } catch (...) {
    p->error = std::current_exception();
    return std::nan("");
  }
}

/// A bracket [lo, hi] of f's sign change, scanning from x0 by factors of `factor`. The scan
/// goes from the uncompressed body towards compression (radius down, mass up): compression
/// only shrinks a body, so the root lies on that side. No monotonicity is assumed (for an
/// n = 1 polytrope the residual even decreases with R): f > 0 means mass is left at the
/// centre, and the first sign change is taken. A trial that fails numerically (typically
/// pressures beyond the EOS's range: a tabulated material's densest row) is too compressed;
/// the scan then bisects (geometrically) between the last good trial and the failed one.
void bracket(const std::function<double(double)>& f, double x0, double factor, double& lo,
             double& hi, const char* what) {
  double x = x0, fx = f(x);  // the uncompressed body must integrate
  double step = factor;
  std::exception_ptr last_failure;
  for (int it = 0; it < 400; ++it) {
    const double x_next = x * step;
    double f_next = 0;
    try {
      f_next = f(x_next);
    } catch (const NumericalError&) {
      last_failure = std::current_exception();
      step = std::sqrt(step);  // closer to the last good trial
      if (std::abs(step - 1.0) < 1e-12) break;
      continue;
    }
    if ((fx > 0) != (f_next > 0)) {
      lo = std::min(x, x_next);
      hi = std::max(x, x_next);
      return;
    }
    x = x_next;
    fx = f_next;
  }
  if (last_failure) std::rethrow_exception(last_failure);
  throw NumericalError(std::string("profile: no ") + what +
                       " gives a hydrostatic body (root not bracketed)");
}

}  // namespace

Profile solve_profile(const ProfileSpec& spec) {
  check_spec(spec);
  GslHandlerOff handler_off;
  const double Ps = spec.surface_pressure, Ts = spec.surface_temperature;
  // Uncompressed body (every layer at surface conditions): the first guess.
  double specific_volume = 0;  // sum f_k / rho_k, m^3/kg
  for (const auto& l : spec.layers) specific_volume += l.mass_fraction / l.eos.density(Ps, Ts);

  const bool mass_given = spec.mass.has_value();
  RootParams rp;
  double x0 = 0;
  if (mass_given) {
    const double M = *spec.mass;
    rp.f = [&spec, M](double R) { return Sweep(spec, R, M).run(nullptr); };
    x0 = std::cbrt(3.0 * M * specific_volume / (4.0 * pi)) * 1.05;
  } else {
    const double R = *spec.radius;
    rp.f = [&spec, R](double M) { return Sweep(spec, R, M).run(nullptr); };
    x0 = (4.0 * pi / 3.0) * R * R * R / specific_volume * 0.95;
  }
  double lo = 0, hi = 0;
  bracket(rp.f, x0, mass_given ? 1.0 / 1.3 : 1.3, lo, hi, mass_given ? "radius" : "mass");

  gsl_function F{root_callback, &rp};
  std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
  if (gsl_root_fsolver_set(solver.get(), &F, lo, hi) != GSL_SUCCESS || rp.error) {
    if (rp.error) std::rethrow_exception(rp.error);
    throw NumericalError("profile: root finding could not start");
  }
  const double width = std::max(1e-14, 1e-4 * spec.tolerance);
  int iterations = 0;
  double x = 0.5 * (lo + hi);
  for (bool converged = false; !converged;) {
    if (++iterations > 200) throw NumericalError("profile: root finding did not converge");
    const int status = gsl_root_fsolver_iterate(solver.get());
    if (rp.error) std::rethrow_exception(rp.error);
    if (status != GSL_SUCCESS)
      throw NumericalError("profile: root finding failed (GSL status " + std::to_string(status) +
                           ")");
    x = gsl_root_fsolver_root(solver.get());
    lo = gsl_root_fsolver_x_lower(solver.get());
    hi = gsl_root_fsolver_x_upper(solver.get());
    converged = gsl_root_test_interval(lo, hi, 0.0, width) == GSL_SUCCESS;
  }

  Profile out;
  out.mass = mass_given ? *spec.mass : x;
  out.radius = mass_given ? x : *spec.radius;
  const double residual = Sweep(spec, out.radius, out.mass).run(&out);
  std::reverse(out.points.begin(), out.points.end());
  out.centre_mass_residual = std::abs(residual);
  out.tolerance = spec.tolerance;
  out.ode_relative_tolerance = ode_rel;
  out.ode_absolute_tolerance = ode_abs;
  out.root_iterations = iterations;
  const ProfilePoint& c = out.points.front();
  out.P_center = c.P;
  out.rho_center = c.rho;
  out.T_center = c.T;
  if (!(out.centre_mass_residual <= spec.tolerance))
    throw NumericalError("profile: the mass left at the centre, " +
                         format_number(out.centre_mass_residual) +
                         " of the total, exceeds the tolerance " + format_number(spec.tolerance));
  return out;
}

int Profile::layer_at(double r) const {
  for (std::size_t k = 0; k < layer_radii.size(); ++k)
    if (r <= layer_radii[k]) return static_cast<int>(k);
  return layer_radii.empty() ? 0 : static_cast<int>(layer_radii.size()) - 1;
}

ProfilePoint Profile::at(double r, int layer) const {
  r = std::clamp(r, 0.0, radius);
  if (layer < 0) layer = layer_at(r);
  // The rows of `layer`: a contiguous run, centre first (layer indices never decrease along
  // the rows), found by binary search: icgen body asks once per particle.
  struct ByLayer {
    bool operator()(const ProfilePoint& p, int k) const { return p.layer < k; }
    bool operator()(int k, const ProfilePoint& p) const { return k < p.layer; }
  };
  const auto [first, last] = std::equal_range(points.begin(), points.end(), layer, ByLayer{});
  if (first == last) throw InputError("profile", "no rows for layer " + std::to_string(layer));
  if (r <= first->r) return *first;
  if (r >= (last - 1)->r) return *(last - 1);
  auto hi =
      std::lower_bound(first, last, r, [](const ProfilePoint& p, double x) { return p.r < x; });
  auto lo = hi - 1;
  const double w = (r - lo->r) / (hi->r - lo->r);
  ProfilePoint p = *lo;
  p.r = r;
  // m in r^3: exact for a shell of uniform density (linear in r is off by ~dr/r near the
  // centre).
  const double r3 = r * r * r, lo3 = lo->r * lo->r * lo->r, hi3 = hi->r * hi->r * hi->r;
  p.m = lo->m + (r3 - lo3) / (hi3 - lo3) * (hi->m - lo->m);
  p.rho = lo->rho + w * (hi->rho - lo->rho);
  p.P = lo->P + w * (hi->P - lo->P);
  p.T = lo->T + w * (hi->T - lo->T);
  p.u = lo->u + w * (hi->u - lo->u);
  return p;
}

double Profile::radius_enclosing(double m) const {
  if (points.empty()) return 0.0;
  if (m <= 0) return 0.0;
  if (m >= mass) return radius;
  auto hi = std::lower_bound(points.begin(), points.end(), m,
                             [](const ProfilePoint& p, double x) { return p.m < x; });
  if (hi == points.begin()) return hi->r;
  auto lo = hi - 1;
  if (hi->m == lo->m) return hi->r;
  const double w = (m - lo->m) / (hi->m - lo->m);
  const double r3 = lo->r * lo->r * lo->r + w * (hi->r * hi->r * hi->r - lo->r * lo->r * lo->r);
  return std::cbrt(r3);
}

}  // namespace sph::icgen
