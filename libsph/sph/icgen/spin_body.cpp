#include "sph/icgen/spin_body.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace sph::icgen {

namespace {

/// The polar-angle cosine that carries the mass a uniform one would at mu on the level of
/// volume-equivalent radius s (see spin_body.hpp): the root of F(m) = F_uniform(mu), with
/// p(m) = [alpha (1 - m^2) + gamma m^2] / 2 on [-1, 1], alpha = s a'/a, gamma = s c'/c
/// (2 alpha + gamma = 3 from a^2 c = s^3). Newton from mu; F is monotone (p > 0).
double redistributed_cosine(double mu, double alpha, double gamma) {
  auto F = [&](double m) {
    return 0.5 * (alpha * (m + 1) + (gamma - alpha) * (m * m * m + 1) / 3);
  };
  const double target = 0.5 * (mu + 1);
  double m = mu;
  for (int it = 0; it < 50; ++it) {
    const double p = 0.5 * (alpha * (1 - m * m) + gamma * m * m);
    const double step = (F(m) - target) / p;
    m = std::clamp(m - step, -1.0, 1.0);
    if (std::abs(step) < 1e-15) break;
  }
  return m;
}

}  // namespace

void spin_up_body(Particles& body, const SpinProfile& spin) {
  auto x = body.vec(Field::position);
  const double R = spin.equivalent.radius;
  const std::size_t n = body.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    if (s > 0) {
      double a = 0, c = 0;
      spin.spheroid_at(s, a, c);
      // d ln a / d ln s and d ln c / d ln s by central differences (one-sided at the ends).
      const double ds = 1e-4 * R;
      const double s_lo = std::max(s - ds, 0.5 * s), s_hi = std::min(s + ds, R);
      double a_lo, c_lo, a_hi, c_hi;
      spin.spheroid_at(s_lo, a_lo, c_lo);
      spin.spheroid_at(s_hi, a_hi, c_hi);
      const double alpha = s * (std::log(a_hi) - std::log(a_lo)) / (s_hi - s_lo);
      const double gamma = 3 - 2 * alpha;
      const double mu = x.z[i] / s;
      const double mu_new = redistributed_cosine(mu, alpha, gamma);
      const double Rxy = std::hypot(x.x[i], x.y[i]);
      const double sin_new = std::sqrt(std::max(0.0, 1 - mu_new * mu_new));
      const double cx = Rxy > 0 ? x.x[i] / Rxy : 1.0, cy = Rxy > 0 ? x.y[i] / Rxy : 0.0;
      x.x[i] = a * sin_new * cx;
      x.y[i] = a * sin_new * cy;
      x.z[i] = c * mu_new;
    }
  }
  set_solid_body_rotation(body, spin.angular_velocity);
}

void set_solid_body_rotation(Particles& body, double omega) {
  const auto x = std::as_const(body).vec(Field::position);
  auto v = body.vec(Field::velocity);
  const std::size_t n = body.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    v.x[i] = -omega * x.y[i];
    v.y[i] = omega * x.x[i];
    v.z[i] = 0.0;
  }
}

double equivalent_radius(const SpinProfile& spin, double x, double y, double z) {
  const double R2 = x * x + y * y, z2 = z * z;
  const double r = std::sqrt(R2 + z2);
  if (r == 0) return 0.0;
  // The level through the point lies between the spheres of its distance scaled by the
  // extreme axis ratios; f(s) = R^2/a^2 + z^2/c^2 - 1 decreases with s.
  auto f = [&](double s) {
    double a = 0, c = 0;
    spin.spheroid_at(s, a, c);
    return R2 / (a * a) + z2 / (c * c) - 1.0;
  };
  double lo = 0.5 * r, hi = 2.0 * r;
  for (int it = 0; it < 200 && hi - lo > 1e-13 * r; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace sph::icgen
