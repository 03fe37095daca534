#pragma once
// Test bodies for the gravity solvers (units G = M = R = 1) and the measures compared against
// direct summation: a uniform sphere, a Plummer sphere and two separated uniform spheres, with
// h = eta (m/rho)^(1/3) from the local mean density, sorted along the Morton curve.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/gravity/gravity.hpp"

namespace sph::test::gravity_bodies {

using sph::Field;
using sph::Particles;
using namespace sph::gravity;
inline constexpr double pi = 3.14159265358979323846;

enum class Body { uniform, plummer, two_bodies };

inline std::array<double, 3> in_ball(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    const double x = u(rng), y = u(rng), z = u(rng);
    if (x * x + y * y + z * z <= 1.0) return {x, y, z};
  }
}

// Total mass 1; h = eta (m/rho)^(1/3) with the local mean density (eta 1.487, Wendland C2 with
// ~100 neighbours, VALIDATION.md). Sorted along the Morton curve.
inline Particles make(Body body, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p(n);
  p.require(Field::position);
  p.require(Field::mass);
  p.require(Field::smoothing_length);
  p.require(Field::acceleration);
  p.require(Field::potential);
  auto x = p.vec(Field::position);
  auto m = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  const double mi = 1.0 / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    double rho = 0;
    std::array<double, 3> r{};
    if (body == Body::uniform) {
      r = in_ball(rng);
      rho = 3.0 / (4 * pi);
    } else if (body == Body::plummer) {
      // Plummer sphere, scale a = 0.2 (Aarseth, Henon & Wielen 1974), truncated at 10 a.
      const double a = 0.2;
      double rad = 0;
      do rad = a / std::sqrt(std::pow(u(rng), -2.0 / 3.0) - 1.0);
      while (rad > 10 * a);
      const auto d = in_ball(rng);
      const double nd = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-300;
      for (int c = 0; c < 3; ++c) r[c] = rad * d[c] / nd;
      rho = 3.0 / (4 * pi * a * a * a) * std::pow(1 + rad * rad / (a * a), -2.5);
    } else {
      // Two uniform spheres, masses 0.8 and 0.2, radii 1 and 0.5, centres 4 apart.
      const bool second = u(rng) < 0.2;
      const auto d = in_ball(rng);
      const double rad = second ? 0.5 : 1.0;
      for (int c = 0; c < 3; ++c) r[c] = rad * d[c] + (c == 0 && second ? 4.0 : 0.0);
      rho = (second ? 0.2 : 0.8) / (4.0 / 3.0 * pi * rad * rad * rad);
    }
    for (int c = 0; c < 3; ++c) x[c][i] = r[c];
    m[i] = mi;
    h[i] = 1.487 * std::cbrt(mi / rho);
  }
  sph::sort_by_morton(p);
  return p;
}

struct Solution {
  std::vector<double> ax, ay, az, pot;
  GravityResult res;
};

inline Solution solve(const Particles& p, const GravityConfig& cfg, sph::ConstVec3Span prev = {}) {
  const std::size_t n = p.size();
  Solution r;
  r.ax.resize(n), r.ay.resize(n), r.az.resize(n), r.pot.resize(n);
  r.res =
      compute_gravity(p.vec(Field::position), p.real(Field::mass), p.real(Field::smoothing_length),
                      cfg, sph::Vec3Span{r.ax, r.ay, r.az}, r.pot, prev);
  return r;
}

inline double rms_relative_error(const Solution& a, const Solution& ref) {
  double s = 0;
  for (std::size_t i = 0; i < a.ax.size(); ++i) {
    const double dx = a.ax[i] - ref.ax[i], dy = a.ay[i] - ref.ay[i], dz = a.az[i] - ref.az[i];
    const double r2 = ref.ax[i] * ref.ax[i] + ref.ay[i] * ref.ay[i] + ref.az[i] * ref.az[i];
    s += (dx * dx + dy * dy + dz * dz) / r2;
  }
  return std::sqrt(s / static_cast<double>(a.ax.size()));
}

// Largest and median relative error, for the printout.
inline std::pair<double, double> max_median_error(const Solution& a, const Solution& ref) {
  std::vector<double> e(a.ax.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double dx = a.ax[i] - ref.ax[i], dy = a.ay[i] - ref.ay[i], dz = a.az[i] - ref.az[i];
    const double r2 = ref.ax[i] * ref.ax[i] + ref.ay[i] * ref.ay[i] + ref.az[i] * ref.az[i];
    e[i] = std::sqrt((dx * dx + dy * dy + dz * dz) / r2);
  }
  std::sort(e.begin(), e.end());
  return {e.back(), e[e.size() / 2]};
}

inline double momentum_ratio(const Particles& p, const Solution& r) {
  const auto m = p.real(Field::mass);
  double px = 0, py = 0, pz = 0, norm = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    px += m[i] * r.ax[i];
    py += m[i] * r.ay[i];
    pz += m[i] * r.az[i];
    norm += m[i] * std::sqrt(r.ax[i] * r.ax[i] + r.ay[i] * r.ay[i] + r.az[i] * r.az[i]);
  }
  return std::sqrt(px * px + py * py + pz * pz) / norm;
}

inline GravityConfig unit_config() {
  GravityConfig c;
  c.G = 1.0;
  return c;
}

}  // namespace sph::test::gravity_bodies
