#include "sph/eos/materials.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <functional>
#include <sstream>

#include "sph/core/error.hpp"
#include "sph/core/root.hpp"
#include "sph/eos/material_data.hpp"
#include "sph/eos/material_ids.hpp"

namespace sph::eos {

namespace {

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

std::string g(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// u on the adiabat du/drho = P/rho^2 from (rho_ref, u_ref) to rho, GSL rk8pd in x = ln rho.
double adiabat_ode(const Material& m, double rho_ref, double u_ref, double rho) {
  if (rho == rho_ref) return u_ref;
  struct Ctx {
    const Material* m;
  } ctx{&m};
  auto rhs = [](double x, const double y[], double dydx[], void* p) -> int {
    const double r = std::exp(x);
    dydx[0] = material_pressure(*static_cast<Ctx*>(p)->m, r, y[0]) / r;
    return std::isfinite(dydx[0]) ? GSL_SUCCESS : GSL_EBADFUNC;
  };
  gsl_odeiv2_system sys{rhs, nullptr, 1, &ctx};
  const double x0 = std::log(rho_ref), x1 = std::log(rho);
  gsl_odeiv2_driver* d =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * (x1 - x0), 1e-6, 1e-12);
  double x = x0, y[1] = {u_ref};
  const int status = gsl_odeiv2_driver_apply(d, &x, x1, y);
  gsl_odeiv2_driver_free(d);
  if (status != GSL_SUCCESS)
    throw NumericalError(m.name + ": adiabat integration failed from rho = " + g(rho_ref) + " to " +
                         g(rho) + " (" + gsl_strerror(status) + ")");
  return y[0];
}

}  // namespace

void Material::finalize(const std::string& where) {
  auto bad = [&](const std::string& what) { throw InputError(where, name + ": " + what); };
  switch (kind) {
    case EosKind::ideal_gas:
      if (!(ideal.gamma > 1.0)) bad("gamma = " + g(ideal.gamma) + " must be > 1");
      if (!(ideal.mu > 0.0)) bad("mu = " + g(ideal.mu) + " must be > 0");
      rho_ref = nan_v;
      break;
    case EosKind::tillotson: {
      const TillotsonParams& p = tillotson;
      if (!(p.rho0 > 0)) bad("rho0 = " + g(p.rho0) + " must be > 0");
      if (!(p.A > 0)) bad("A = " + g(p.A) + " must be > 0");
      if (!(p.E0 > 0)) bad("E0 = " + g(p.E0) + " must be > 0");
      if (!(p.E_iv >= 0 && p.E_cv > p.E_iv))
        bad("need 0 <= E_iv < E_cv (E_iv = " + g(p.E_iv) + ", E_cv = " + g(p.E_cv) + ")");
      if (!(p.c_v > 0)) bad("c_v = " + g(p.c_v) + " must be > 0");
      if (!(p.eta_zero >= 0 && p.eta_min >= p.eta_zero && p.eta_min < 1))
        bad("need 0 <= eta_zero <= eta_min < 1 (eta_zero = " + g(p.eta_zero) +
            ", eta_min = " + g(p.eta_min) + ")");
      if (!(p.c_min_fraction >= 0))
        bad("c_min_fraction = " + g(p.c_min_fraction) + " must be >= 0");
      if (!std::isfinite(p.P_min)) bad("P_min must be finite");
      const TillotsonParams q = p;
      // u_cold on [1e-4, 50] rho0, 4001 points: dx = 4e-3 in ln rho, Hermite error ~1e-10 relative.
      cold = std::make_shared<ColdCurve>(
          [q](double rho, double u) { return tillotson_pressure(q, rho, u); }, p.rho0,
          1e-4 * p.rho0, 50.0 * p.rho0, 4001);
      rho_ref = p.rho0;
      break;
    }
    case EosKind::table:
      if (!table) bad("no table loaded");
      if (!(rho_ref > 0)) {
        try {
          rho_ref = material_density(*this, 1e5, 300.0);
        } catch (const std::exception&) {
          rho_ref = nan_v;
        }
      }
      break;
  }
}

double material_pressure(const Material& m, double rho, double u) {
  return evaluate_state(m, rho, u).P;
}

double material_temperature(const Material& m, double rho, double u) {
  switch (m.kind) {
    case EosKind::ideal_gas:
      return u / m.ideal.c_v();
    case EosKind::tillotson:
      return std::fmax((u - (*m.cold)(rho)) / m.tillotson.c_v, 0.0);
    case EosKind::table:
      return m.table->interpolate(rho, u).T;
  }
  return nan_v;
}

double material_entropy(const Material& m, double rho, double u) {
  switch (m.kind) {
    case EosKind::ideal_gas:
      return ideal_gas_entropy(m.ideal, rho, u);
    case EosKind::tillotson:
      return nan_v;
    case EosKind::table:
      return m.table->has_entropy() ? m.table->interpolate(rho, u).s : nan_v;
  }
  return nan_v;
}

double material_internal_energy(const Material& m, double rho, double T) {
  switch (m.kind) {
    case EosKind::ideal_gas:
      return m.ideal.c_v() * T;
    case EosKind::tillotson:
      return (*m.cold)(rho) + m.tillotson.c_v * T;
    case EosKind::table:
      return m.table->internal_energy(rho, T);
  }
  return nan_v;
}

double material_density(const Material& m, double P, double T) {
  const std::string what = m.name + ": density at P = " + g(P) + " Pa, T = " + g(T) + " K";
  if (m.kind == EosKind::ideal_gas) {
    const double u = material_internal_energy(m, 1.0, T);
    if (!(P > 0 && u > 0)) throw NumericalError(what + ": needs P > 0 and T > 0 for an ideal gas");
    return P / ((m.ideal.gamma - 1.0) * u);
  }
  double lo, hi;
  if (m.kind == EosKind::tillotson) {
    lo = m.cold->rho_min();
    hi = m.cold->rho_max();
  } else {
    lo = m.table->rho_min();
    hi = m.table->rho_max();
  }
  auto f = [&](double rho) {
    return material_pressure(m, rho, material_internal_energy(m, rho, T)) - P;
  };
  // Scan down from the densest state to the first density where P(rho, T) <= P: the root of
  // the condensed branch (the one a hydrostatic body follows).
  const int n = 800;
  const double step = std::pow(lo / hi, 1.0 / n);
  double r_prev = hi, f_prev = f(hi);
  if (!(f_prev > 0))
    throw NumericalError(what + ": above the densest state of the material's range (rho = " +
                         g(hi) + " kg/m^3 gives P = " + g(f_prev + P) + " Pa)");
  for (int k = 1; k <= n; ++k) {
    const double r = (k == n) ? lo : hi * std::pow(step, k);
    const double fr = f(r);
    if (fr <= 0) {
      if (fr == 0) return r;
      // Brent in ln rho: the pressure is smoother there over wide brackets.
      const double x = brent_root([&](double xl) { return f(std::exp(xl)); }, std::log(r),
                                  std::log(r_prev), what);
      return std::exp(x);
    }
    r_prev = r;
    f_prev = fr;
  }
  throw NumericalError(what + ": P(rho, T) stays above P down to rho = " + g(lo) + " kg/m^3");
}

double material_internal_energy_on_adiabat(const Material& m, double rho_ref, double u_ref,
                                           double rho) {
  switch (m.kind) {
    case EosKind::ideal_gas:
      return u_ref * std::pow(rho / rho_ref, m.ideal.gamma - 1.0);
    case EosKind::tillotson:
      return adiabat_ode(m, rho_ref, u_ref, rho);
    case EosKind::table: {
      if (!m.table->has_entropy()) return adiabat_ode(m, rho_ref, u_ref, rho);
      const double s_ref = m.table->interpolate(rho_ref, u_ref).s;
      double u_lo, u_hi;
      m.table->u_range(rho, u_lo, u_hi);
      auto h = [&](double lu) { return m.table->interpolate(rho, std::exp(lu)).s - s_ref; };
      const double a = std::log(u_lo), b = std::log(u_hi);
      const double ha = h(a), hb = h(b);
      if (ha >= 0) return u_lo;  // below the table's coldest state: clamp (documented)
      if (hb <= 0) return u_hi;
      return std::exp(brent_root(h, a, b, m.name + ": adiabat at rho = " + g(rho)));
    }
  }
  return nan_v;
}

// ---- Materials ---------------------------------------------------------------------------

Materials::Materials() {
  slot_.fill(-1);
}

Materials Materials::with_builtins() {
  Materials m;
  for (const auto& b : builtin_materials()) m.add(b);
  return m;
}

void Materials::add(Material m) {
  if (m.id < 0 || m.id > max_id)
    throw InputError("material " + std::to_string(m.id), "material IDs run from 0 to 999");
  auto& s = slot_[static_cast<std::size_t>(m.id)];
  if (s >= 0) {
    materials_[static_cast<std::size_t>(s)] = std::move(m);
  } else {
    s = static_cast<std::int16_t>(materials_.size());
    materials_.push_back(std::move(m));
  }
}

void Materials::add_builtin(std::int64_t id) {
  const Material* b = find_builtin_material(id);
  if (b == nullptr)
    throw InputError("material " + std::to_string(id),
                     material_name(id) + " has no built-in parameters" +
                         (is_known_material_id(id) && id >= 300 && id < 500
                              ? " (a tabulated material: give its table file)"
                              : ""));
  add(*b);
}

void Materials::configure(std::int64_t id, const MaterialKeys& keys, const std::string& where,
                          const std::filesystem::path& base_dir) {
  add(material_from_keys(id, keys, where, base_dir, lookup(id)));
}

void Materials::require(std::span<const std::int64_t> ids, const std::string& where) const {
  for (std::int64_t id : ids)
    if (!has(id))
      throw InputError(where, "material ID " + std::to_string(id) + " (" + material_name(id) +
                                  ") has no equation of state in this run");
}

const Material& Materials::material(std::int64_t id) const {
  const Material* m = lookup(id);
  if (m == nullptr)
    throw InputError("material " + std::to_string(id),
                     material_name(id) + " has no equation of state in this run");
  return *m;
}

std::vector<std::int64_t> Materials::ids() const {
  std::vector<std::int64_t> v;
  for (std::int64_t i = 0; i <= max_id; ++i)
    if (has(i)) v.push_back(i);
  return v;
}

bool Materials::lowest_internal_energy_is_zero() const {
  for (const Material& m : materials_)
    if (m.kind == EosKind::tillotson) return false;
  return true;
}

double Materials::pressure(std::int64_t id, double rho, double u) const {
  return state(id, rho, u).P;
}
double Materials::temperature(std::int64_t id, double rho, double u) const {
  const Material* m = lookup(id);
  return m ? material_temperature(*m, rho, u) : kNaN;
}
double Materials::entropy(std::int64_t id, double rho, double u) const {
  const Material* m = lookup(id);
  return m ? material_entropy(*m, rho, u) : kNaN;
}
double Materials::internal_energy(std::int64_t id, double rho, double T) const {
  return material_internal_energy(material(id), rho, T);
}
double Materials::density(std::int64_t id, double P, double T) const {
  return material_density(material(id), P, T);
}
double Materials::internal_energy_on_adiabat(std::int64_t id, double rho_ref, double u_ref,
                                             double rho) const {
  return material_internal_energy_on_adiabat(material(id), rho_ref, u_ref, rho);
}
double Materials::reference_density(std::int64_t id) const {
  return material(id).rho_ref;
}

}  // namespace sph::eos
