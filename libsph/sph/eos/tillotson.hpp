#pragma once
// Tillotson (1962) equation of state in the form of Melosh (1989, Impact Cratering, app. II,
// eqs. AII-1 to AII-5) and Benz & Asphaug (1999, sec. 2):
//   eta = rho/rho0, mu = eta - 1, nu = 1/eta - 1, omega = u/(E0 eta^2) + 1
//   compressed (rho >= rho0, or u <= E_iv):  P_c = (a + b/omega) rho u + A mu + B mu^2
//   expanded   (rho <  rho0 and u >= E_cv):  P_e = a rho u + [b rho u/omega + A mu e^{-beta nu}]
//                                                    e^{-alpha nu^2}
//   hybrid     (rho <  rho0, E_iv < u < E_cv): P = [(u - E_iv) P_e + (E_cv - u) P_c]/(E_cv - E_iv)
// The sound speed in each branch is c^2 = (dP/drho)_s = (dP/drho)_u + (P/rho^2)(dP/du)_rho
// (first law, du = P/rho^2 drho at constant entropy), from the branch's analytic partials. In
// the hybrid region c^2 is the same linear blend in u of the two branches' c^2 (as SWIFT's
// tillotson.h does), not the derivative of the blended P: that derivative carries the weight's
// term (P/rho^2)(P_e - P_c)/(E_cv - E_iv), and in far-expanded debris P_c -> B - A (-2.3e10 Pa
// for iron), so at rho ~ 0.07 kg/m^3 it gave c ~ 370 km/s, 100 times the expanded-state value.
// That stiffness is real only in a sliver of u below E_cv (where the blend climbs from the
// floor to P_e, ~100 J/kg wide there), yet one such particle set the signal velocity of all its
// neighbours and stalled the 1e6-particle giant impact's time step. The blend is continuous at
// E_iv and E_cv, where the derivative jumped.
//
// Pressure floor, tension and low-density cut-off (see sph/eos/material_data.cpp for the values
// and VALIDATION.md for WoMa / SWIFT / miluphcuda):
//  - P_min: P = max(P, P_min). Default 0 (WoMa's choice; SWIFT's 0.01 Pa is the same in effect).
//    A fluid without a strength model cannot hold tension: negative pressures only drive the
//    SPH tensile instability. A strength model may set P_min < 0 to allow tension.
//  - eta_zero < eta_min: the compressed branch P_c is ramped linearly to zero between
//    eta_min and eta_zero (SWIFT's cold-expanded cut-off). It matters where B > A (water, ice):
//    there A mu + B mu^2 -> B - A > 0 as eta -> 0, a spurious large pressure in cold, very
//    expanded material. Defaults follow SWIFT: 0.875/0.925 for water and ice, off (0) for
//    iron, granite, basalt (for them P_c < 0 there and the floor already applies).
//  - c_min_fraction: c^2 >= (c_min_fraction)^2 A/rho0. Default 1, SWIFT's floor c^2 >= A/rho0,
//    which keeps the time step and the viscous signal speed finite where P is floored
//    (miluphcuda uses about 0.01). Set 0 to see the bare dP/drho.
#include <cmath>

namespace sph::eos {

struct TillotsonParams {
  double rho0 = 0;  ///< reference density, kg/m^3
  double a = 0, b = 0;
  double A = 0, B = 0;  ///< Pa
  double E0 = 0;        ///< J/kg
  double E_iv = 0;      ///< energy of incipient vaporisation, J/kg
  double E_cv = 0;      ///< energy of complete vaporisation, J/kg
  double alpha = 0, beta = 0;
  double c_v = 0;               ///< specific heat for T, J/kg/K (not part of Tillotson 1962)
  double P_min = 0;             ///< pressure floor, Pa (see above)
  double eta_zero = 0;          ///< below: P_c = 0 (cold-expanded cut-off)
  double eta_min = 0;           ///< above: P_c in full; linear ramp in between
  double c_min_fraction = 1.0;  ///< c^2 >= c_min_fraction^2 A / rho0
};

/// One branch's pressure before the floor, with its partial derivatives.
struct TillotsonRaw {
  double P;
  double dP_drho;  ///< at constant u
  double dP_du;    ///< at constant rho
};

/// Which branch of the Tillotson formula a state uses.
enum class TillotsonRegion { compressed, expanded, hybrid };

inline TillotsonRegion tillotson_region(const TillotsonParams& p, double rho, double u) {
  if (rho >= p.rho0 || u <= p.E_iv) return TillotsonRegion::compressed;
  if (u >= p.E_cv) return TillotsonRegion::expanded;
  return TillotsonRegion::hybrid;
}

namespace detail {
// Compressed branch P_c with the cold-expanded ramp g(eta), and its partials.
inline TillotsonRaw tillotson_compressed(const TillotsonParams& p, double rho, double u) {
  const double eta = rho / p.rho0;
  const double mu = eta - 1.0;
  const double wm1 = u / (p.E0 * eta * eta);  // omega - 1
  const double w = wm1 + 1.0;
  const double bw = p.b / w;
  double P = (p.a + bw) * rho * u + p.A * mu + p.B * mu * mu;
  // d(omega)/d(rho) = -2 (omega - 1)/rho ; d(omega)/du = 1/(E0 eta^2)
  double dPr = p.a * u + bw * u + 2.0 * bw * u * wm1 / w + (p.A + 2.0 * p.B * mu) / p.rho0;
  double dPu = p.a * rho + bw * rho - bw * rho * u / (w * p.E0 * eta * eta);
  if (eta < p.eta_min) {
    if (eta <= p.eta_zero) return {0.0, 0.0, 0.0};
    const double span = p.eta_min - p.eta_zero;
    const double g = (eta - p.eta_zero) / span;
    dPr = g * dPr + P / (span * p.rho0);
    dPu *= g;
    P *= g;
  }
  return {P, dPr, dPu};
}

// Expanded branch P_e and its partials.
inline TillotsonRaw tillotson_expanded(const TillotsonParams& p, double rho, double u) {
  const double eta = rho / p.rho0;
  const double mu = eta - 1.0;
  const double nu = 1.0 / eta - 1.0;
  const double wm1 = u / (p.E0 * eta * eta);
  const double w = wm1 + 1.0;
  const double bw = p.b / w;
  const double e1 = std::exp(-p.beta * nu);
  const double e2 = std::exp(-p.alpha * nu * nu);
  const double dnu = -p.rho0 / (rho * rho);  // d(nu)/d(rho)
  const double X = bw * rho * u + p.A * mu * e1;
  const double dX =
      bw * u + 2.0 * bw * u * wm1 / w + p.A * e1 / p.rho0 - p.A * mu * p.beta * e1 * dnu;
  const double de2 = -2.0 * p.alpha * nu * e2 * dnu;
  const double P = p.a * rho * u + X * e2;
  const double dPr = p.a * u + dX * e2 + X * de2;
  const double dPu = p.a * rho + (bw * rho - bw * rho * u / (w * p.E0 * eta * eta)) * e2;
  return {P, dPr, dPu};
}
}  // namespace detail

namespace detail {
// c^2 of one branch: (dP/drho)_u + (P/rho^2)(dP/du)_rho.
inline double branch_sound_speed_sq(const TillotsonRaw& r, double rho) {
  return r.dP_drho + r.P / (rho * rho) * r.dP_du;
}
}  // namespace detail

/// Tillotson pressure and c^2 before the floors, in the region that (rho, u) falls in; in the
/// hybrid region both are the u-blend of the two branches (see the header comment).
struct TillotsonUnfloored {
  double P;
  double c2;
};

inline TillotsonUnfloored tillotson_unfloored(const TillotsonParams& p, double rho, double u) {
  const TillotsonRegion region = tillotson_region(p, rho, u);
  if (region == TillotsonRegion::hybrid) {
    const TillotsonRaw pc = detail::tillotson_compressed(p, rho, u);
    const TillotsonRaw pe = detail::tillotson_expanded(p, rho, u);
    const double f = (u - p.E_iv) / (p.E_cv - p.E_iv);
    return {f * pe.P + (1.0 - f) * pc.P, f * detail::branch_sound_speed_sq(pe, rho) +
                                             (1.0 - f) * detail::branch_sound_speed_sq(pc, rho)};
  }
  const TillotsonRaw r = region == TillotsonRegion::compressed
                             ? detail::tillotson_compressed(p, rho, u)
                             : detail::tillotson_expanded(p, rho, u);
  return {r.P, detail::branch_sound_speed_sq(r, rho)};
}

/// The lowest u (J/kg) the kicks let a particle reach at density rho: omega = 1/2, i.e.
/// u = -E0 eta^2 / 2. Tillotson's formula holds for u < 0 (u is measured from the reference
/// state, and the SPH energy equation takes a particle below the cold curve where its summed
/// density and its du/dt disagree, e.g. a compressed particle that starts at u = 0 and
/// expands); it breaks down only at omega = 0, u = -E0 eta^2, where b/omega diverges. A floor
/// at u = 0 held such particles while their pressure still did work: it created energy (4e-3
/// of the total in a 2000-particle basalt hit-and-run, all of that run's error). The bound at
/// omega = 1/2 keeps b/omega within twice its reference value; SPH errors reach ~1e-4 of it.
inline double tillotson_lowest_internal_energy(const TillotsonParams& p, double rho) {
  const double eta = rho / p.rho0;
  return -0.5 * p.E0 * eta * eta;
}

/// Floored pressure (Pa).
inline double tillotson_pressure(const TillotsonParams& p, double rho, double u) {
  return std::fmax(tillotson_unfloored(p, rho, u).P, p.P_min);
}

/// Pressure and sound speed together (the hot path).
inline void tillotson_state(const TillotsonParams& p, double rho, double u, double& P, double& c) {
  const TillotsonUnfloored r = tillotson_unfloored(p, rho, u);
  const double c2_floor = p.c_min_fraction * p.c_min_fraction * p.A / p.rho0;
  if (r.P < p.P_min) {  // floored: P does not change with rho or u
    P = p.P_min;
    c = std::sqrt(c2_floor);
    return;
  }
  P = r.P;
  c = std::sqrt(std::fmax(r.c2, c2_floor));
}

}  // namespace sph::eos
