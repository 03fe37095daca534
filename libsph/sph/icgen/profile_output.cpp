#include "sph/icgen/profile_output.hpp"

#include <cmath>
#include <cstdio>

#include "sph/core/error.hpp"

namespace sph::icgen {
namespace {

std::string num(double x, int digits) {
  // JSON and CSV readers choke on inf/nan; a profile never holds them (the solver throws).
  if (!std::isfinite(x)) throw NumericalError("profile output: non-finite value");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

std::string json_array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i], 17);
  return s + "]";
}

std::string json_string(const std::string& text) {
  std::string s = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') s += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    s += c;
  }
  return s + "\"";
}

}  // namespace

namespace {

std::string csv(const Profile& profile, const SpinProfile* spin) {
  std::string out = "r,m_enc,rho,P,T,u,material_id";
  out += spin ? ",r_equatorial,r_polar\n" : "\n";
  out.reserve(out.size() + profile.points.size() * 160);
  for (std::size_t i = 0; i < profile.points.size(); ++i) {
    const auto& p = profile.points[i];
    out += num(p.r, 15) + ',' + num(p.m, 15) + ',' + num(p.rho, 15) + ',' + num(p.P, 15) + ',' +
           num(p.T, 15) + ',' + num(p.u, 15) + ',' + std::to_string(p.material_id);
    if (spin) out += ',' + num(spin->equatorial[i], 15) + ',' + num(spin->polar[i], 15);
    out += '\n';
  }
  return out;
}

/// The summary's keys without the closing brace (`more` keys follow).
std::string summary(const Profile& p, const ProfileSpec& spec, bool more);

}  // namespace

std::string profile_csv(const Profile& profile) {
  return csv(profile, nullptr);
}

std::string spin_profile_csv(const SpinProfile& profile) {
  return csv(profile.equivalent, &profile);
}

std::string profile_summary_json(const Profile& p, const ProfileSpec& spec) {
  return summary(p, spec, false) + "}\n";
}

std::string spin_profile_summary_json(const SpinProfile& sp, const ProfileSpec& spec) {
  std::string s = summary(sp.equivalent, spec, true);
  auto key = [&s](const char* k, const std::string& v, bool last = false) {
    s += std::string("  \"") + k + "\": " + v + (last ? "\n" : ",\n");
  };
  key("spin_period", num(sp.period, 17));
  key("angular_velocity", num(sp.angular_velocity, 17));
  key("equatorial_radius", num(sp.equatorial_radius, 17));
  key("polar_radius", num(sp.polar_radius, 17));
  key("flattening", num(sp.flattening, 17));
  key("J2", num(sp.J2, 17));
  key("polar_moment_of_inertia", num(sp.polar_moment_of_inertia, 17));
  key("angular_momentum", num(sp.angular_momentum, 17));
  key("layer_equatorial_radii", json_array(sp.layer_equatorial_radii));
  key("layer_polar_radii", json_array(sp.layer_polar_radii));
  key("spin_iterations", std::to_string(sp.iterations));
  key("spin_potential_mismatch", num(sp.potential_mismatch, 17), true);
  return s + "}\n";
}

namespace {

std::string summary(const Profile& p, const ProfileSpec& spec, bool more) {
  std::string s = "{\n";
  auto key = [&s](const char* k, const std::string& v, bool last = false) {
    s += std::string("  \"") + k + "\": " + v + (last ? "\n" : ",\n");
  };
  key("mass", num(p.mass, 17));
  key("radius", num(p.radius, 17));
  key("layer_radii", json_array(p.layer_radii));
  key("P_center", num(p.P_center, 17));
  key("rho_center", num(p.rho_center, 17));
  key("T_center", num(p.T_center, 17));
  key("P_boundaries", json_array(p.P_boundaries));
  key("moment_of_inertia_factor", num(p.moment_of_inertia_factor, 17));
  key("tolerance", num(p.tolerance, 17));
  key("T_boundaries", json_array(p.T_boundaries));
  key("centre_mass_residual", num(p.centre_mass_residual, 17));
  key("ode_relative_tolerance", num(p.ode_relative_tolerance, 17));
  key("ode_absolute_tolerance", num(p.ode_absolute_tolerance, 17));
  key("root_iterations", std::to_string(p.root_iterations));
  key("surface_pressure", num(spec.surface_pressure, 17));
  key("surface_temperature", num(spec.surface_temperature, 17));
  key("rows", std::to_string(p.points.size()));
  std::string layers = "[";
  for (std::size_t k = 0; k < spec.layers.size(); ++k) {
    const auto& l = spec.layers[k];
    layers += std::string(k ? ", " : "") + "{\"material\": " + json_string(l.eos.name) +
              ", \"material_id\": " + std::to_string(l.eos.material_id) +
              ", \"mass_fraction\": " + num(l.mass_fraction, 17) +
              ", \"thermal\": " + json_string(to_string(l.thermal)) +
              ", \"outer_radius\": " + num(p.layer_radii.at(k), 17) + "}";
  }
  key("layers", layers + "]", !more);
  return s;
}

}  // namespace

std::string spin_summary_line(const SpinProfile& sp, const std::string& program) {
  char line[400];
  std::snprintf(line, sizeof line,
                "%s: spinning about z with period %.6g h: equatorial radius %.6g km, polar %.6g "
                "km, flattening %.4g, J2 %.4g, L = %.4g kg m^2/s (%d iterations, equator-pole "
                "potential mismatch %.1e)\n",
                program.c_str(), sp.period / 3600, sp.equatorial_radius / 1e3,
                sp.polar_radius / 1e3, sp.flattening, sp.J2, sp.angular_momentum, sp.iterations,
                sp.potential_mismatch);
  return line;
}

}  // namespace sph::icgen
