#include "sph/icgen/spin_body.hpp"

#include <cmath>
#include <cstddef>

namespace sph::icgen {

void spin_up_body(Particles& body, const SpinProfile& spin) {
  auto x = body.vec(Field::position);
  auto v = body.vec(Field::velocity);
  const double omega = spin.angular_velocity;
  const std::size_t n = body.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    if (s > 0) {
      double a = 0, c = 0;
      spin.spheroid_at(s, a, c);
      x.x[i] *= a / s;
      x.y[i] *= a / s;
      x.z[i] *= c / s;
    }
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
