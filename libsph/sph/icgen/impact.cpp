#include "sph/icgen/impact.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/icgen/body.hpp"

namespace sph::icgen {
namespace {

std::string g17(double x) {
  return format_number(x, 17);
}
std::string g6(double x) {
  return format_number(x, 6);
}

struct Radial {
  double vc2, one_minus_b2, b2, rc, mu;
  /// v_r^2 at r = r_c + s^2, written so that the s^2 factor is explicit (no cancellation
  /// near contact, and a finite integrand for a grazing contact at periapsis):
  /// v_r^2 = v_c^2 (1 - b^2) + s^2 [v_c^2 b^2 (2 r_c + s^2) / r^2 - 2 mu / (r r_c)].
  double vr2(double s) const {
    const double s2 = s * s, r = rc + s2;
    return vc2 * one_minus_b2 + s2 * (vc2 * b2 * (2 * rc + s2) / (r * r) - 2 * mu / (r * rc));
  }
};

double integrand(double s, void* params) {
  const auto* q = static_cast<const Radial*>(params);
  const double v2 = q->vr2(s);
  // dt = dr / |v_r|, dr = 2 s ds.
  return v2 > 0 ? 2 * s / std::sqrt(v2) : 0.0;
}

}  // namespace

ImpactOrbit solve_impact_orbit(const ImpactOrbitSpec& sp) {
  if (!(sp.mass_target > 0) || !(sp.mass_impactor > 0))
    throw InputError("--target/--impactor", "body masses must be positive, got " +
                                                g6(sp.mass_target) + " and " +
                                                g6(sp.mass_impactor) + " kg");
  if (!(sp.contact_distance > 0) || !std::isfinite(sp.contact_distance))
    throw InputError("--target/--impactor",
                     "contact distance R_t + R_i must be positive, got " + g6(sp.contact_distance));
  if (!(sp.contact_speed > 0) || !std::isfinite(sp.contact_speed))
    throw InputError("--speed",
                     "the speed at contact must be positive, got " + g6(sp.contact_speed) + " m/s");
  if (!(sp.impact_parameter >= 0 && sp.impact_parameter <= 1))
    throw InputError("--impact-parameter/--angle",
                     "b = sin(angle) must be in [0, 1], got " + g6(sp.impact_parameter));
  if (!(sp.initial_distance >= sp.contact_distance) || !std::isfinite(sp.initial_distance))
    throw InputError("--separation", "the initial distance " + g6(sp.initial_distance) +
                                         " m is below contact (" + g6(sp.contact_distance) + " m)");
  const double mu = sp.gravitational_constant * (sp.mass_target + sp.mass_impactor);
  const double rc = sp.contact_distance, vc = sp.contact_speed, b = sp.impact_parameter;
  const double r0 = sp.initial_distance;
  ImpactOrbit o;
  o.v_c = vc;
  o.b = b;
  o.angle_deg = std::asin(b) * 180.0 / constants::pi;
  o.v_esc = std::sqrt(2 * mu / rc);
  o.specific_energy = 0.5 * vc * vc - mu / rc;
  o.v_inf = o.specific_energy > 0 ? std::sqrt(2 * o.specific_energy) : 0.0;
  o.specific_angular_momentum = rc * vc * b;
  const double h = o.specific_angular_momentum;
  o.eccentricity = std::sqrt(std::max(0.0, 1 + 2 * o.specific_energy * h * h / (mu * mu)));

  const Radial q{vc * vc, (1 - b) * (1 + b), b * b, rc, mu};
  const double s_end = std::sqrt(r0 - rc);
  if (b == 1.0 && vc * vc <= mu / rc && r0 > rc)
    throw InputError("--speed", "a grazing contact at " + g6(vc) +
                                    " m/s (at most the circular speed " + g6(std::sqrt(mu / rc)) +
                                    " m/s) is the orbit's apoapsis: the bodies never were farther "
                                    "apart");
  const double vr2_0 = q.vr2(s_end);
  if (r0 > rc && !(vr2_0 > 0)) {
    const double ra = o.specific_energy < 0
                          ? (h > 0 ? h * h / mu / (1 - o.eccentricity) : mu / -o.specific_energy)
                          : INFINITY;
    throw InputError("--separation", "the bound orbit (v_c = " + g6(vc / o.v_esc) +
                                         " v_esc) never reaches the initial distance " + g6(r0) +
                                         " m: its apoapsis is " + g6(ra) +
                                         " m; use a smaller separation");
  }
  const double vt = h / r0, vr = -std::sqrt(std::max(0.0, vr2_0));
  o.initial_speed = std::hypot(vt, vr);
  // Rotate so that the relative velocity is along +x; mirror so that the impactor is at y > 0.
  // The velocity makes the angle psi = atan2(v_t, v_r) with the radial direction.
  const double psi = std::atan2(vt, vr);
  o.r0 = {r0 * std::cos(psi), r0 * std::sin(psi), 0.0};
  o.v0 = {o.initial_speed, 0.0, 0.0};

  if (s_end > 0) {
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    std::unique_ptr<gsl_integration_workspace, void (*)(gsl_integration_workspace*)> w(
        gsl_integration_workspace_alloc(2000), gsl_integration_workspace_free);
    gsl_function f{&integrand, const_cast<Radial*>(&q)};
    double t = 0, err = 0;
    int status = gsl_integration_qags(&f, 0.0, s_end, 0.0, 1e-12, 2000, w.get(), &t, &err);
    if (status == GSL_EROUND || status == GSL_EMAXITER)
      status = gsl_integration_qags(&f, 0.0, s_end, 0.0, 1e-10, 2000, w.get(), &t, &err);
    gsl_set_error_handler(old);
    if (status != GSL_SUCCESS || !std::isfinite(t))
      throw NumericalError("icgen impact: time to contact: quadrature failed (" +
                           std::string(gsl_strerror(status)) + "), estimate " + g6(t) + " s +- " +
                           g6(err));
    o.contact_time = t;
  }
  return o;
}

BodySummary summarise_body(const io::Snapshot& body, const std::string& where) {
  const Particles& p = body.particles;
  if (p.empty()) throw InputError(where, "the body has no particles");
  if (body.header.dimension != 3)
    throw InputError(where, "/Header Dimension is " + std::to_string(body.header.dimension) +
                                ": a body for an impact is three-dimensional");
  if (!p.has(Field::position) || !p.has(Field::mass) || !p.has(Field::velocity))
    throw InputError(where, "the body needs Coordinates, Velocities and Masses");
  BodySummary s;
  const auto m = p.real(Field::mass);
  const ConstVec3Span x = p.vec(Field::position), v = p.vec(Field::velocity);
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.mass += m[i];
    for (int c = 0; c < 3; ++c) {
      s.com[static_cast<std::size_t>(c)] += m[i] * x[c][i];
      s.com_velocity[static_cast<std::size_t>(c)] += m[i] * v[c][i];
    }
  }
  for (std::size_t c = 0; c < 3; ++c) {
    s.com[c] /= s.mass;
    s.com_velocity[c] /= s.mass;
  }
  for (const auto& [key, value] : body.parameters) {
    if (key != body_radius_key) continue;
    try {
      s.radius = std::stod(value);
    } catch (const std::exception&) {
      throw InputError(where, std::string("/Parameters ") + body_radius_key +
                                  " is not a number: '" + value + "'");
    }
    if (!(s.radius > 0) || !std::isfinite(s.radius))
      throw InputError(
          where, std::string("/Parameters ") + body_radius_key + " must be positive, got " + value);
    s.radius_source = "profile radius (/Parameters body:radius)";
  }
  if (s.radius_source.empty()) {
    for (std::size_t i = 0; i < p.size(); ++i)
      s.radius = std::max(
          s.radius, std::sqrt(std::pow(x.x[i] - s.com[0], 2) + std::pow(x.y[i] - s.com[1], 2) +
                              std::pow(x.z[i] - s.com[2], 2)));
    s.radius_source = "largest particle distance from the centre of mass";
    // A single particle (a point mass) has no extent: such a body needs body:radius.
    if (!(s.radius > 0))
      throw InputError(where,
                       std::string("a body of zero extent needs /Parameters ") + body_radius_key);
  }
  return s;
}

namespace {

/// The spin axis a body's file gives (body:spin_axis), or nothing for a body without spin.
std::optional<std::array<double, 3>> file_spin_axis(const io::Snapshot& body) {
  bool spinning = false;
  std::array<double, 3> axis{0, 0, 1};
  for (const auto& [key, value] : body.parameters) {
    if (key == body_spin_period_key) spinning = true;
    if (key == body_spin_axis_key) {
      std::istringstream in(value);
      in >> axis[0] >> axis[1] >> axis[2];
    }
  }
  if (!spinning) return std::nullopt;
  return axis;
}

/// Turn `p` about `s.com` (velocities about s.com_velocity) by the smallest rotation taking the
/// unit vector `from` to `to` (Rodrigues' formula; a half turn about x or y if they oppose).
/// Returns the new axis as a "x y z" string.
std::string turn_spin_axis(Particles& p, const BodySummary& s, std::array<double, 3> from,
                           std::array<double, 3> to, const std::string& option) {
  auto unit = [&](std::array<double, 3>& a, const char* what) {
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(n > 0) || !std::isfinite(n))
      throw InputError(option, std::string(what) + " is not a direction");
    for (double& x : a) x /= n;
  };
  unit(from, "the body's spin axis");
  unit(to, "the axis");
  const double k[3] = {from[1] * to[2] - from[2] * to[1], from[2] * to[0] - from[0] * to[2],
                       from[0] * to[1] - from[1] * to[0]};
  const double cos_t = from[0] * to[0] + from[1] * to[1] + from[2] * to[2];
  double R[3][3];
  if (cos_t < -1 + 1e-12) {  // opposite: a half turn about an axis normal to `from`
    double n[3] = {0, 0, 0};
    n[std::abs(from[0]) < 0.9 ? 0 : 1] = 1;
    const double d = n[0] * from[0] + n[1] * from[1] + n[2] * from[2];
    for (int i = 0; i < 3; ++i) n[i] -= d * from[i];
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& x : n) x /= nn;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[i][j] = 2 * n[i] * n[j] - (i == j ? 1 : 0);
  } else {
    // R = I + [k]x + [k]x^2 / (1 + cos), k = from x to.
    const double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double k2 = 0;
        for (int l = 0; l < 3; ++l) k2 += K[i][l] * K[l][j];
        R[i][j] = (i == j ? 1 : 0) + K[i][j] + k2 / (1 + cos_t);
      }
  }
  Vec3Span x = p.vec(Field::position), v = p.vec(Field::velocity);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx[3] = {x.x[i] - s.com[0], x.y[i] - s.com[1], x.z[i] - s.com[2]};
    const double dv[3] = {v.x[i] - s.com_velocity[0], v.y[i] - s.com_velocity[1],
                          v.z[i] - s.com_velocity[2]};
    for (int c = 0; c < 3; ++c) {
      const auto cc = static_cast<std::size_t>(c);
      x[c][i] = s.com[cc] + R[c][0] * dx[0] + R[c][1] * dx[1] + R[c][2] * dx[2];
      v[c][i] = s.com_velocity[cc] + R[c][0] * dv[0] + R[c][1] * dv[1] + R[c][2] * dv[2];
    }
  }
  return g17(to[0]) + " " + g17(to[1]) + " " + g17(to[2]);
}

}  // namespace

ImpactResult assemble_impact(const io::Snapshot& target, const io::Snapshot& impactor,
                             const ImpactSetup& setup) {
  ImpactResult res;
  res.target = summarise_body(target, "--target");
  res.impactor = summarise_body(impactor, "--impactor");
  if (setup.angle_deg.has_value() == setup.impact_parameter.has_value())
    throw InputError("--angle/--impact-parameter", "give exactly one of them");
  double b = 0;
  if (setup.angle_deg) {
    const double a = *setup.angle_deg;
    if (!(a >= 0 && a <= 90))
      throw InputError("--angle", "must be in [0, 90] degrees (0 = head on), got " + g6(a));
    b = a == 90 ? 1.0 : std::sin(a * constants::pi / 180.0);
  } else {
    b = *setup.impact_parameter;
  }
  if (!(setup.separation >= 1) || !std::isfinite(setup.separation))
    throw InputError("--separation",
                     "must be >= 1 (units of R_t + R_i), got " + g6(setup.separation));
  ImpactOrbitSpec sp;
  sp.mass_target = res.target.mass;
  sp.mass_impactor = res.impactor.mass;
  sp.contact_distance = res.target.radius + res.impactor.radius;
  sp.initial_distance = setup.separation * sp.contact_distance;
  sp.impact_parameter = b;
  sp.gravitational_constant = setup.gravitational_constant;
  const double v_esc = std::sqrt(2 * setup.gravitational_constant *
                                 (sp.mass_target + sp.mass_impactor) / sp.contact_distance);
  if (!(setup.speed > 0) || !std::isfinite(setup.speed))
    throw InputError("--speed", "must be positive, got " + g6(setup.speed));
  sp.contact_speed = setup.speed_unit == SpeedUnit::vesc ? setup.speed * v_esc : setup.speed * 1e3;
  // Newtonian gravity and SPH have no business near c (issue 25, item 9: 1e6 km/s passed).
  if (!(sp.contact_speed < 0.1 * constants::speed_of_light))
    throw InputError("--speed", g6(sp.contact_speed / 1e3) +
                                    " km/s at contact is not below 0.1 c (30 000 km/s): "
                                    "Newtonian dynamics does not hold there");
  res.orbit = solve_impact_orbit(sp);
  const ImpactOrbit& o = res.orbit;

  const double M = sp.mass_target + sp.mass_impactor;
  const double ft = sp.mass_impactor / M, fi = sp.mass_target / M;
  io::Snapshot& out = res.snapshot;
  Particles t = target.particles;
  Particles im = impactor.particles;
  for (Field f : im.fields()) t.require(f);
  for (Field f : t.fields()) im.require(f);
  std::string target_axis, impactor_axis;
  auto orient = [](Particles& p, const io::Snapshot& body, const BodySummary& s,
                   const std::optional<std::array<double, 3>>& to, const std::string& option,
                   std::string& axis_out) {
    const auto axis = file_spin_axis(body);
    if (axis) axis_out = g17((*axis)[0]) + " " + g17((*axis)[1]) + " " + g17((*axis)[2]);
    if (!to) return;
    if (!axis)
      throw InputError(option, "the body does not spin (its file has no /Parameters " +
                                   std::string(body_spin_period_key) +
                                   "): make it with icgen body --spin-period");
    axis_out = turn_spin_axis(p, s, *axis, *to, option);
  };
  orient(t, target, res.target, setup.target_spin_axis, "--target-spin-axis", target_axis);
  orient(im, impactor, res.impactor, setup.impactor_spin_axis, "--impactor-spin-axis",
         impactor_axis);
  auto shift = [](Particles& p, const BodySummary& s, double sign, double frac,
                  const ImpactOrbit& orb) {
    Vec3Span x = p.vec(Field::position), v = p.vec(Field::velocity);
    for (int c = 0; c < 3; ++c) {
      const auto cc = static_cast<std::size_t>(c);
      const double dx = sign * frac * orb.r0[cc] - s.com[cc];
      const double dv = sign * frac * orb.v0[cc] - s.com_velocity[cc];
      for (std::size_t i = 0; i < p.size(); ++i) {
        x[c][i] += dx;
        v[c][i] += dv;
      }
    }
  };
  shift(t, res.target, -1.0, ft, o);
  shift(im, res.impactor, +1.0, fi, o);
  if (t.has(Field::particle_id)) {
    std::int64_t max_id = 0;
    for (std::int64_t id : t.integer(Field::particle_id)) max_id = std::max(max_id, id);
    for (std::int64_t& id : im.integer(Field::particle_id)) id += max_id;
  }
  out.particles = std::move(t);
  out.particles.append(im);
  double extent = 0;
  {
    const ConstVec3Span x = std::as_const(out.particles).vec(Field::position);
    for (std::size_t i = 0; i < out.particles.size(); ++i)
      extent = std::max({extent, std::abs(x.x[i]), std::abs(x.y[i]), std::abs(x.z[i])});
  }
  out.header.box_size = {4 * extent, 4 * extent, 4 * extent};
  out.header.periodic = false;
  out.header.dimension = 3;
  out.parameters = {
      {"icgen:command", "impact"},
      {"impact:contact_time", g17(o.contact_time)},
      {"impact:v_esc", g17(o.v_esc)},
      {"impact:v_inf", g17(o.v_inf)},
      {"impact:v_c", g17(o.v_c)},
      {"impact:v_initial", g17(o.initial_speed)},
      {"impact:b", g17(o.b)},
      {"impact:angle_deg", g17(o.angle_deg)},
      {"impact:eccentricity", g17(o.eccentricity)},
      {"impact:specific_energy", g17(o.specific_energy)},
      {"impact:contact_distance", g17(sp.contact_distance)},
      {"impact:initial_distance", g17(sp.initial_distance)},
      {"impact:separation", g17(setup.separation)},
      {"impact:target_mass", g17(sp.mass_target)},
      {"impact:impactor_mass", g17(sp.mass_impactor)},
      {"impact:target_radius", g17(res.target.radius)},
      {"impact:impactor_radius", g17(res.impactor.radius)},
      {"impact:target_particles", std::to_string(target.particles.size())},
      {"impact:impactor_particles", std::to_string(impactor.particles.size())},
  };
  if (!target_axis.empty()) out.parameters.emplace_back("impact:target_spin_axis", target_axis);
  if (!impactor_axis.empty())
    out.parameters.emplace_back("impact:impactor_spin_axis", impactor_axis);
  for (const auto& [k, v] : target.parameters) out.parameters.emplace_back("target_" + k, v);
  for (const auto& [k, v] : impactor.parameters) out.parameters.emplace_back("impactor_" + k, v);
  return res;
}

}  // namespace sph::icgen
