#include "sph/analysis/group_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "sph/core/constants.hpp"

namespace sph::analysis {

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}
std::string format_json_number(double v) {
  return std::isfinite(v) ? format_number(v) : "null";
}

Spin spin_about(const Particles& particles, std::span<const std::uint32_t> members,
                const std::array<double, 3>& centre, const std::array<double, 3>& velocity) {
  // I about the unit axis n of L: sum m |d - (d.n) n|^2.
  const auto m = particles.real(Field::mass);
  const auto x = particles.vec(Field::position);
  const auto v = particles.vec(Field::velocity);
  Spin s;
  auto& L = s.angular_momentum;
  for (std::uint32_t i : members) {
    const double d[3] = {x.x[i] - centre[0], x.y[i] - centre[1], x.z[i] - centre[2]};
    const double u[3] = {v.x[i] - velocity[0], v.y[i] - velocity[1], v.z[i] - velocity[2]};
    L[0] += m[i] * (d[1] * u[2] - d[2] * u[1]);
    L[1] += m[i] * (d[2] * u[0] - d[0] * u[2]);
    L[2] += m[i] * (d[0] * u[1] - d[1] * u[0]);
  }
  const double Lmag = std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
  s.period = std::numeric_limits<double>::infinity();
  if (Lmag > 0) {
    const double n[3] = {L[0] / Lmag, L[1] / Lmag, L[2] / Lmag};
    double I = 0;
    for (std::uint32_t i : members) {
      const double d[3] = {x.x[i] - centre[0], x.y[i] - centre[1], x.z[i] - centre[2]};
      const double dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
      I += m[i] * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - dn * dn);
    }
    s.period = 2 * constants::pi * I / Lmag;
  }
  return s;
}

GroupSummary summarise_group(const Particles& particles, std::span<const std::uint32_t> members,
                             bool spin) {
  GroupSummary g;
  g.n_particles = members.size();
  const auto m = particles.real(Field::mass);
  const auto x = particles.vec(Field::position);
  const bool has_v = particles.has(Field::velocity);
  const bool has_mat = particles.has(Field::material_id);
  double mx[3] = {0, 0, 0}, mv[3] = {0, 0, 0};
  for (std::uint32_t i : members) {
    g.mass += m[i];
    for (int c = 0; c < 3; ++c) {
      mx[c] += m[i] * x[c][i];
      if (has_v) mv[c] += m[i] * particles.vec(Field::velocity)[c][i];
    }
    if (has_mat) g.material_mass[particles.integer(Field::material_id)[i]] += m[i];
  }
  if (g.mass > 0)
    for (int c = 0; c < 3; ++c) {
      g.com[static_cast<std::size_t>(c)] = mx[c] / g.mass;
      g.velocity[static_cast<std::size_t>(c)] = mv[c] / g.mass;
    }
  if (spin && has_v) {
    const Spin sp = spin_about(particles, members, g.com, g.velocity);
    g.angular_momentum = sp.angular_momentum;
    g.spin_period = sp.period;
  }
  return g;
}

std::vector<std::int64_t> materials_present(const Particles& particles) {
  if (!particles.has(Field::material_id)) return {};
  const auto id = particles.integer(Field::material_id);
  std::set<std::int64_t> s(id.begin(), id.end());
  return {s.begin(), s.end()};
}

std::string format_tsv(const GroupTable& t) {
  std::ostringstream s;
  s << "id\tn_particles\tmass\tmass_fraction\tx\ty\tz\tvx\tvy\tvz";
  for (auto id : t.materials) s << "\tmass_" << id;
  const bool spin = t.kind == "remnants";
  if (spin)
    s << "\tspin_period\tL_x\tL_y\tL_z\taxis_b_over_a\taxis_c_over_a\tvolume_alpha\tvolume_hull"
         "\tradius_equiv\tbulk_density";
  s << "\n";
  for (const auto& g : t.groups) {
    s << g.id << '\t' << g.n_particles << '\t' << format_number(g.mass) << '\t'
      << format_number(g.mass_fraction);
    for (double c : g.com) s << '\t' << format_number(c);
    for (double c : g.velocity) s << '\t' << format_number(c);
    for (auto id : t.materials) {
      auto it = g.material_mass.find(id);
      s << '\t' << format_number(it == g.material_mass.end() ? 0.0 : it->second);
    }
    if (spin) {
      s << '\t' << format_number(g.spin_period.value_or(std::nan("")));
      for (int c = 0; c < 3; ++c)
        s << '\t'
          << format_number(g.angular_momentum ? (*g.angular_momentum)[static_cast<std::size_t>(c)]
                                              : std::nan(""));
      const GroupShape shape = g.shape.value_or(GroupShape{});
      for (double v : {shape.axis_b_over_a, shape.axis_c_over_a, shape.volume_alpha,
                       shape.volume_hull, shape.radius_equiv, shape.bulk_density})
        s << '\t' << format_number(v);
    }
    s << "\n";
  }
  return s.str();
}

std::string format_json(const GroupTable& t) {
  std::ostringstream s;
  s << "{\"total_mass\": " << format_json_number(t.total_mass)
    << ", \"unbound_mass\": " << format_json_number(t.unbound_mass);
  for (const auto& [k, v] : t.extra_totals) s << ", \"" << k << "\": " << format_json_number(v);
  s << ", \"" << t.kind << "\": [";
  const bool spin = t.kind == "remnants";
  for (std::size_t k = 0; k < t.groups.size(); ++k) {
    const auto& g = t.groups[k];
    s << (k ? ",\n  " : "\n  ") << "{\"id\": " << g.id << ", \"n_particles\": " << g.n_particles
      << ", \"mass\": " << format_json_number(g.mass)
      << ", \"mass_fraction\": " << format_json_number(g.mass_fraction)
      << ", \"x\": " << format_json_number(g.com[0]) << ", \"y\": " << format_json_number(g.com[1])
      << ", \"z\": " << format_json_number(g.com[2])
      << ", \"vx\": " << format_json_number(g.velocity[0])
      << ", \"vy\": " << format_json_number(g.velocity[1])
      << ", \"vz\": " << format_json_number(g.velocity[2]);
    for (auto id : t.materials) {
      auto it = g.material_mass.find(id);
      s << ", \"mass_" << id
        << "\": " << format_json_number(it == g.material_mass.end() ? 0.0 : it->second);
    }
    if (spin) {
      s << ", \"spin_period\": " << format_json_number(g.spin_period.value_or(std::nan("")));
      const char* names[3] = {"L_x", "L_y", "L_z"};
      for (int c = 0; c < 3; ++c)
        s << ", \"" << names[c] << "\": "
          << format_json_number(g.angular_momentum
                                    ? (*g.angular_momentum)[static_cast<std::size_t>(c)]
                                    : std::nan(""));
      const GroupShape shape = g.shape.value_or(GroupShape{});
      const std::pair<const char*, double> numbers[] = {
          {"axis_b_over_a", shape.axis_b_over_a},
          {"axis_c_over_a", shape.axis_c_over_a},
          {"volume_alpha", shape.volume_alpha},
          {"volume_hull", shape.volume_hull},
          {"radius_equiv", shape.radius_equiv},
          {"bulk_density", shape.bulk_density},
          {"surface_area_alpha", shape.surface_area_alpha},
          {"alpha_radius", shape.alpha_radius}};
      for (const auto& [key, v] : numbers) s << ", \"" << key << "\": " << format_json_number(v);
      const char* axis_names[3] = {"axis_a", "axis_b", "axis_c"};
      for (std::size_t a = 0; a < 3; ++a) {
        const auto& u = shape.axes[a];
        s << ", \"" << axis_names[a] << "\": [" << format_json_number(u[0]) << ", "
          << format_json_number(u[1]) << ", " << format_json_number(u[2]) << "]";
      }
    }
    s << "}";
  }
  s << (t.groups.empty() ? "]}\n" : "\n]}\n");
  return s.str();
}

}  // namespace sph::analysis
