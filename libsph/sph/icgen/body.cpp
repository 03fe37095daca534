#include "sph/icgen/body.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sph/core/error.hpp"
#include "sph/icgen/shells.hpp"

namespace sph::icgen {
namespace {

/// SplitMix64 (Steele, Lea & Flood 2014): independent streams per shell from one seed, so the
/// shells can be filled in parallel and the body does not depend on the thread count.
std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
double uniform(std::uint64_t& state) {
  return static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53;
}

/// Layers' boundary masses: m_enc at the inner and outer radius of layer L.
double layer_inner_mass(const Profile& p, int layer) {
  if (layer == 0) return 0.0;
  return p.at(p.layer_radii[static_cast<std::size_t>(layer - 1)], layer).m;
}
double layer_outer_mass(const Profile& p, int layer) {
  if (static_cast<std::size_t>(layer) + 1 == p.layer_radii.size()) return p.mass;
  return p.at(p.layer_radii[static_cast<std::size_t>(layer)], layer).m;
}

}  // namespace

BodyLayout plan_body_shells(const Profile& p, std::size_t particles) {
  const std::size_t n_layers = p.layer_radii.size();
  if (particles < std::max<std::size_t>(1, n_layers))
    throw InputError("--particles", "need at least one particle per layer (" +
                                        std::to_string(n_layers) + "), got " +
                                        std::to_string(particles));
  BodyLayout out;
  const double m0 = p.mass / static_cast<double>(particles);
  for (std::size_t L = 0; L < n_layers; ++L) {
    const int layer = static_cast<int>(L);
    const double r_in = L == 0 ? 0.0 : p.layer_radii[L - 1];
    const double r_out = p.layer_radii[L];
    const double m_in = layer_inner_mass(p, layer);
    const double m_layer = layer_outer_mass(p, layer) - m_in;
    const auto n_layer = static_cast<std::size_t>(std::max(1.0, std::round(m_layer / m0)));
    const double m = m_layer / static_cast<double>(n_layer);
    out.layer_particles.push_back(n_layer);
    out.layer_particle_mass.push_back(m);

    // n(r) = int_{r_in}^r dr / s(r), s = (m / rho)^(1/3), by the trapezoidal rule on a fine
    // grid (the shells' count only has to be about right; masses are exact regardless).
    constexpr int grid = 4096;
    std::vector<double> rr(grid + 1), nn(grid + 1, 0.0);
    auto inv_s = [&](double r) { return std::cbrt(p.at(r, layer).rho / m); };
    double prev = inv_s(r_in);
    rr[0] = r_in;
    for (int i = 1; i <= grid; ++i) {
      rr[static_cast<std::size_t>(i)] = r_in + (r_out - r_in) * i / grid;
      const double cur = inv_s(rr[static_cast<std::size_t>(i)]);
      nn[static_cast<std::size_t>(i)] = nn[static_cast<std::size_t>(i - 1)] +
                                        0.5 * (prev + cur) * (r_out - r_in) / grid;
      prev = cur;
    }
    const double n_total = nn.back();
    const auto k_shells =
        static_cast<std::size_t>(std::max(1.0, std::min(std::round(n_total),
                                                        static_cast<double>(n_layer))));
    // Cumulative particle counts at the shell boundaries.
    std::vector<std::size_t> cum{0};
    for (std::size_t k = 1; k < k_shells; ++k) {
      const double target = n_total * static_cast<double>(k) / static_cast<double>(k_shells);
      const auto it = std::lower_bound(nn.begin(), nn.end(), target);
      const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - nn.begin()));
      const double f = (target - nn[i - 1]) / (nn[i] - nn[i - 1]);
      const double r_k = rr[i - 1] + f * (rr[i] - rr[i - 1]);
      const double mass_below = p.at(r_k, layer).m - m_in;
      const auto c = static_cast<std::size_t>(std::max(0.0, std::round(mass_below / m)));
      if (c > cum.back() && c < n_layer) cum.push_back(c);
    }
    cum.push_back(n_layer);
    for (std::size_t k = 1; k < cum.size(); ++k) {
      BodyShell s;
      s.layer = layer;
      s.count = cum[k] - cum[k - 1];
      s.particle_mass = m;
      s.r_inner = k == 1 ? r_in : p.radius_enclosing(m_in + static_cast<double>(cum[k - 1]) * m);
      s.r_outer = k + 1 == cum.size()
                      ? r_out
                      : p.radius_enclosing(m_in + static_cast<double>(cum[k]) * m);
      const double half = m_in + (static_cast<double>(cum[k - 1]) + 0.5 * static_cast<double>(s.count)) * m;
      s.r = (L == 0 && k == 1 && s.count == 1) ? 0.0 : p.radius_enclosing(half);
      // radius_enclosing does not know layers: keep the radius inside this shell.
      s.r = std::clamp(s.r, s.r_inner, s.r_outer);
      s.first = out.particles;
      out.particles += s.count;
      out.shells.push_back(s);
    }
  }
  return out;
}

Particles place_body(const Profile& p, const BodyLayout& layout, const BodyOptions& options) {
  if (!(options.eta > 0) || !std::isfinite(options.eta))
    throw InputError("--eta", "must be a positive number, got " + std::to_string(options.eta));
  Particles parts(layout.particles);
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::density, Field::pressure, Field::particle_id,
                  Field::material_id})
    parts.require(f);
  Vec3Span x = parts.vec(Field::position);
  std::span<double> mass = parts.real(Field::mass), h = parts.real(Field::smoothing_length),
                    u = parts.real(Field::internal_energy), rho = parts.real(Field::density),
                    P = parts.real(Field::pressure);
  std::span<std::int64_t> id = parts.integer(Field::particle_id),
                          mat = parts.integer(Field::material_id);
  const auto n_shells = static_cast<std::ptrdiff_t>(layout.shells.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t k = 0; k < n_shells; ++k) {
    const BodyShell& s = layout.shells[static_cast<std::size_t>(k)];
    const ProfilePoint q = p.at(s.r, s.layer);
    std::uint64_t state = options.seed * 0x100000001b3ULL + static_cast<std::uint64_t>(k);
    splitmix(state);
    const double u1 = uniform(state), u2 = uniform(state), u3 = uniform(state);
    const std::array<double, 9> R = random_rotation(u1, u2, u3);
    const std::vector<Vec3> pts = sea_unit_sphere(s.count);
    const double hh = options.eta * std::cbrt(s.particle_mass / q.rho);
    for (std::size_t j = 0; j < s.count; ++j) {
      const std::size_t i = s.first + j;
      const Vec3& v = pts[j];
      x.x[i] = s.r * (R[0] * v[0] + R[1] * v[1] + R[2] * v[2]);
      x.y[i] = s.r * (R[3] * v[0] + R[4] * v[1] + R[5] * v[2]);
      x.z[i] = s.r * (R[6] * v[0] + R[7] * v[1] + R[8] * v[2]);
      mass[i] = s.particle_mass;
      rho[i] = q.rho;
      u[i] = q.u;
      P[i] = q.P;
      h[i] = hh;
      id[i] = static_cast<std::int64_t>(i) + 1;
      mat[i] = p.material_ids[static_cast<std::size_t>(s.layer)];
    }
  }
  return parts;
}

Particles place_body(const Profile& p, const BodyOptions& options) {
  return place_body(p, plan_body_shells(p, options.particles), options);
}

}  // namespace sph::icgen
