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

std::string profile_csv(const Profile& profile) {
  std::string out = "r,m_enc,rho,P,T,u,material_id\n";
  out.reserve(out.size() + profile.points.size() * 128);
  for (const auto& p : profile.points) {
    out += num(p.r, 15) + ',' + num(p.m, 15) + ',' + num(p.rho, 15) + ',' + num(p.P, 15) + ',' +
           num(p.T, 15) + ',' + num(p.u, 15) + ',' + std::to_string(p.material_id) + '\n';
  }
  return out;
}

std::string profile_summary_json(const Profile& p, const ProfileSpec& spec) {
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
  key("layers", layers + "]", true);
  return s + "}\n";
}

}  // namespace sph::icgen
