#include "sph/analysis/disk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sph/analysis/shrinking_sphere.hpp"
#include "sph/core/error.hpp"

namespace sph::analysis {

namespace {

struct Frame {
  double M = 0, radius = 0;  // M: the planet members' mass; radius: R_p
  std::array<double, 3> R{0, 0, 0}, V{0, 0, 0};
};

// Centre, velocity and SPH-volume radius of the planet's body (step 2 of disk.hpp).
void body_frame(const Particles& p, const std::vector<char>& body, Frame& f) {
  const auto m = p.real(Field::mass);
  const auto rho = p.real(Field::density);
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  double M = 0, sx[3] = {0, 0, 0}, sv[3] = {0, 0, 0}, volume = 0;
  for (std::size_t i = 0; i < body.size(); ++i) {
    if (!body[i]) continue;
    M += m[i];
    volume += m[i] / rho[i];
    for (int c = 0; c < 3; ++c) {
      sx[c] += m[i] * x[c][i];
      sv[c] += m[i] * v[c][i];
    }
  }
  if (!(M > 0)) throw InputError("snapshot", "the planet's body lost all its particles");
  for (std::size_t c = 0; c < 3; ++c) {
    f.R[c] = sx[c] / M;
    f.V[c] = sv[c] / M;
  }
  f.radius = std::cbrt(3.0 * volume / (4.0 * constants::pi));
}

// Step 3 of disk.hpp for a mass `mass` at d, u in the planet's frame, with `planet_other`
// the planet's mass without it; also the equivalent circular orbit radius a_eq.
DiskComponent classify(const std::array<double, 3>& d, const std::array<double, 3>& u,
                       double mass, double planet_other, double G, double radius, double& a_eq) {
  const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double mu = G * (planet_other + mass);
  const double hx = d[1] * u[2] - d[2] * u[1], hy = d[2] * u[0] - d[0] * u[2],
               hz = d[0] * u[1] - d[1] * u[0];
  const double h2 = hx * hx + hy * hy + hz * hz;
  a_eq = h2 / mu;
  if (r < radius) return DiskComponent::planet;
  const double energy = 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) - mu / r;
  if (energy >= 0) return DiskComponent::escaping;
  // Periapsis q = a (1 - ecc), a = -mu / (2 energy), ecc = sqrt(1 + 2 energy h^2 / mu^2);
  // written as q = h^2 / (mu (1 + ecc)), which stays accurate for nearly circular orbits.
  const double ecc = std::sqrt(std::max(0.0, 1.0 + 2.0 * energy * h2 / (mu * mu)));
  const double q = h2 / (mu * (1.0 + ecc));
  return q <= radius ? DiskComponent::planet : DiskComponent::disk;
}

}  // namespace

DiskResult find_disk(const Particles& p, const DiskOptions& opt) {
  if (!(opt.satellite_density > 0))
    throw InputError("--satellite-density",
                     "must be positive, got " + std::to_string(opt.satellite_density));
  if (!(opt.dense_fraction >= 0 && opt.dense_fraction < 1))
    throw InputError("--dense-fraction",
                     "must be in [0, 1), got " + std::to_string(opt.dense_fraction));
  if (opt.max_iterations < 1)
    throw InputError("--max-iterations",
                     "must be at least 1, got " + std::to_string(opt.max_iterations));
  for (Field f : {Field::velocity, Field::density})
    if (!p.has(f)) throw InputError(std::string(info(f).swift_name), "needed by the disk analysis");
  const auto rho = p.real(Field::density);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(rho[i] > 0))
      throw InputError(std::string(info(Field::density).swift_name),
                       "particle " + std::to_string(i) + " has density " +
                           std::to_string(rho[i]) + " (must be positive)");

  RemnantOptions seed_opt = opt.remnant;
  seed_opt.merge_bound = false;
  const RemnantResult seed = find_remnants(p, seed_opt);
  if (seed.table.groups.empty())
    throw InputError("snapshot", "no remnant of at least " +
                                     std::to_string(seed_opt.min_particles) +
                                     " particles to seed the planet");

  const std::size_t n = p.size();
  const auto m = p.real(Field::mass);
  const auto x = p.vec(Field::position);
  DiskResult res;
  res.component.assign(n, DiskComponent::escaping);
  // The body starts from the seed's densest concentration (shrinking_sphere.hpp: the centre of
  // the planet, not the centre of mass of a planet and a companion bound to it), taking the
  // seed's dense members within 2 R_p0, R_p0 from the volume of all of them.
  std::vector<double> seed_rho;
  std::vector<std::uint32_t> seed_members;
  double volume = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (seed.remnant_id[i] == 1) {
      res.component[i] = DiskComponent::planet;
      seed_rho.push_back(rho[i]);
      seed_members.push_back(static_cast<std::uint32_t>(i));
    }
  std::nth_element(seed_rho.begin(), seed_rho.begin() + seed_rho.size() / 2, seed_rho.end());
  const double rho_cut = opt.dense_fraction * seed_rho[seed_rho.size() / 2];
  for (std::size_t i = 0; i < n; ++i)
    if (res.component[i] == DiskComponent::planet && rho[i] >= rho_cut) volume += m[i] / rho[i];
  // Within 2 R_p of the centre: the whole body, but not a companion further out.
  auto near_body = [&](std::size_t i, const std::array<double, 3>& c, double radius) {
    const double dx = x.x[i] - c[0], dy = x.y[i] - c[1], dz = x.z[i] - c[2];
    return dx * dx + dy * dy + dz * dz < 4.0 * radius * radius;
  };
  const std::array<double, 3> start = shrinking_sphere_centre(p, seed_members);
  const double radius0 = std::cbrt(3.0 * volume / (4.0 * constants::pi));
  std::vector<char> body(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    body[i] = res.component[i] == DiskComponent::planet && rho[i] >= rho_cut &&
              near_body(i, start, radius0);

  // Companions: the other bound remnants, each classified as one body on its orbit (as Timpe
  // et al. 2023 treat a second remnant). Particle by particle, each member would be judged by
  // the planet's pull on its own mass, not the pair's orbit.
  const std::size_t n_comp = seed.table.groups.size();
  std::vector<GroupSummary> companions(n_comp);
  std::vector<std::uint32_t> companion_first(n_comp, 0);  // a member, to read its class
  for (std::size_t k = 1; k < n_comp; ++k) {
    std::vector<std::uint32_t> mem;
    for (std::size_t i = 0; i < n; ++i)
      if (seed.remnant_id[i] == static_cast<std::int64_t>(k + 1))
        mem.push_back(static_cast<std::uint32_t>(i));
    companions[k] = summarise_group(p, mem);
    companion_first[k] = mem.front();
  }
  const auto v = p.vec(Field::velocity);
  const double G = opt.remnant.G;
  std::vector<double> a_eq(n, 0.0);
  Frame f;
  res.converged = false;
  const auto sn = static_cast<std::int64_t>(n);
  for (int it = 1; it <= opt.max_iterations; ++it) {
    res.iterations = it;
    body_frame(p, body, f);
    f.M = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (res.component[i] == DiskComponent::planet) f.M += m[i];
    std::vector<DiskComponent> next(n), companion_class(n_comp);
    std::vector<double> companion_a_eq(n_comp, 0.0);
    for (std::size_t k = 1; k < n_comp; ++k) {
      const GroupSummary& c = companions[k];
      std::array<double, 3> d, u;
      for (std::size_t j = 0; j < 3; ++j) d[j] = c.com[j] - f.R[j], u[j] = c.velocity[j] - f.V[j];
      // Its members are all in one class: one of them tells whether it is in the planet now.
      const bool member = res.component[companion_first[k]] == DiskComponent::planet;
      companion_class[k] = classify(d, u, c.mass, member ? f.M - c.mass : f.M, G, f.radius,
                                    companion_a_eq[k]);
    }
    std::vector<char> next_body(n);
#pragma omp parallel for schedule(static)
    for (std::int64_t ii = 0; ii < sn; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      if (seed.remnant_id[i] >= 2) {
        const auto k = static_cast<std::size_t>(seed.remnant_id[i] - 1);
        next[i] = companion_class[k];
        a_eq[i] = companion_a_eq[k];
      } else {
        const std::array<double, 3> d{x.x[i] - f.R[0], x.y[i] - f.R[1], x.z[i] - f.R[2]};
        const std::array<double, 3> u{v.x[i] - f.V[0], v.y[i] - f.V[1], v.z[i] - f.V[2]};
        const bool member = res.component[i] == DiskComponent::planet;
        next[i] = classify(d, u, m[i], member ? f.M - m[i] : f.M, G, f.radius, a_eq[i]);
      }
      next_body[i] =
          next[i] == DiskComponent::planet && rho[i] >= rho_cut && near_body(i, f.R, f.radius);
    }
    const bool same = next == res.component && next_body == body;
    res.component = std::move(next);
    body = std::move(next_body);
    if (same) {
      res.converged = true;
      break;
    }
  }

  std::vector<std::uint32_t> members[3];
  for (std::size_t i = 0; i < n; ++i) {
    members[static_cast<int>(res.component[i])].push_back(static_cast<std::uint32_t>(i));
    res.total_mass += m[i];
  }
  GroupSummary* out[3] = {&res.planet, &res.disk, &res.escaping};
  for (int c = 0; c < 3; ++c) {
    *out[c] = summarise_group(p, members[c]);
    out[c]->id = c;
    out[c]->mass_fraction = res.total_mass > 0 ? out[c]->mass / res.total_mass : 0.0;
    const Spin sp = spin_about(p, members[c], f.R, f.V);
    out[c]->angular_momentum = sp.angular_momentum;
    if (c == 0) out[c]->spin_period = sp.period;
  }
  res.planet_radius = f.radius;
  for (std::uint32_t i : members[0]) {
    const double dx = x.x[i] - f.R[0], dy = x.y[i] - f.R[1], dz = x.z[i] - f.R[2];
    if (dx * dx + dy * dy + dz * dz < f.radius * f.radius) res.mass_within_planet_radius += m[i];
  }
  const double M_p = res.planet.mass;
  const double rho_p = M_p / (4.0 / 3.0 * constants::pi * std::pow(f.radius, 3));
  res.roche_radius = 2.456 * f.radius * std::cbrt(rho_p / opt.satellite_density);
  for (std::uint32_t i : members[1])
    if (a_eq[i] > res.roche_radius) res.disk_mass_beyond_roche += m[i];
  const auto& L = *res.disk.angular_momentum;
  const double L_D = std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
  const double M_s =
      1.9 * L_D / std::sqrt(G * M_p * res.roche_radius) - 1.1 * res.disk.mass;  // M_esc = 0
  res.predicted_satellite_mass = std::max(M_s, 0.0);
  return res;
}

namespace {

const char* component_name(int c) {
  static const char* names[3] = {"planet", "disk", "escaping"};
  return names[c];
}

}  // namespace

std::string format_disk_tsv(const DiskResult& r, const std::vector<std::int64_t>& materials) {
  std::ostringstream s;
  s << "component\tn_particles\tmass\tmass_fraction\tx\ty\tz\tvx\tvy\tvz";
  for (auto id : materials) s << "\tmass_" << id;
  s << "\tspin_period\tL_x\tL_y\tL_z\n";
  const GroupSummary* rows[3] = {&r.planet, &r.disk, &r.escaping};
  for (int c = 0; c < 3; ++c) {
    const GroupSummary& g = *rows[c];
    s << component_name(c) << '\t' << g.n_particles << '\t' << format_number(g.mass) << '\t'
      << format_number(g.mass_fraction);
    for (double v : g.com) s << '\t' << format_number(v);
    for (double v : g.velocity) s << '\t' << format_number(v);
    for (auto id : materials) {
      auto it = g.material_mass.find(id);
      s << '\t' << format_number(it == g.material_mass.end() ? 0.0 : it->second);
    }
    s << '\t' << format_number(g.spin_period.value_or(std::nan("")));
    for (double v : g.angular_momentum.value_or(std::array<double, 3>{0, 0, 0}))
      s << '\t' << format_number(v);
    s << '\n';
  }
  return s.str();
}

std::string format_disk_json(const DiskResult& r, const std::vector<std::int64_t>& materials) {
  std::ostringstream s;
  s << "{\"total_mass\": " << format_json_number(r.total_mass)
    << ", \"planet_radius\": " << format_json_number(r.planet_radius)
    << ", \"mass_within_planet_radius\": " << format_json_number(r.mass_within_planet_radius)
    << ", \"roche_radius\": " << format_json_number(r.roche_radius)
    << ", \"disk_mass_beyond_roche\": " << format_json_number(r.disk_mass_beyond_roche)
    << ", \"predicted_satellite_mass\": " << format_json_number(r.predicted_satellite_mass)
    << ", \"iterations\": " << r.iterations
    << ", \"converged\": " << (r.converged ? "true" : "false") << ", \"components\": [";
  const GroupSummary* rows[3] = {&r.planet, &r.disk, &r.escaping};
  const char* axes[3] = {"L_x", "L_y", "L_z"};
  for (int c = 0; c < 3; ++c) {
    const GroupSummary& g = *rows[c];
    s << (c ? ",\n  " : "\n  ") << "{\"component\": \"" << component_name(c)
      << "\", \"n_particles\": " << g.n_particles << ", \"mass\": " << format_json_number(g.mass)
      << ", \"mass_fraction\": " << format_json_number(g.mass_fraction);
    const char* pos[6] = {"x", "y", "z", "vx", "vy", "vz"};
    for (int k = 0; k < 3; ++k) s << ", \"" << pos[k] << "\": " << format_json_number(g.com[k]);
    for (int k = 0; k < 3; ++k)
      s << ", \"" << pos[k + 3] << "\": " << format_json_number(g.velocity[k]);
    for (auto id : materials) {
      auto it = g.material_mass.find(id);
      s << ", \"mass_" << id
        << "\": " << format_json_number(it == g.material_mass.end() ? 0.0 : it->second);
    }
    s << ", \"spin_period\": " << format_json_number(g.spin_period.value_or(std::nan("")));
    const auto L = g.angular_momentum.value_or(std::array<double, 3>{0, 0, 0});
    for (int k = 0; k < 3; ++k) s << ", \"" << axes[k] << "\": " << format_json_number(L[k]);
    s << "}";
  }
  s << "\n]}\n";
  return s.str();
}

}  // namespace sph::analysis
