#include "sph/icgen/shells.hpp"

#include <cmath>
#include <stdexcept>

#include "sph/core/constants.hpp"

namespace sph::icgen {
namespace {

constexpr double pi = constants::pi;

/// Colatitude of the boundary of a polar cap holding `k` of `n` equal areas:
/// 4 pi sin^2(theta / 2) = k (4 pi / n)  (Kegerreis et al. 2019, eq. 3 and eq. 10).
double cap_colatitude(double k, double n) {
  return 2.0 * std::asin(std::sqrt(std::min(1.0, k / n)));
}

}  // namespace

std::vector<std::size_t> sea_collar_counts(std::size_t n) {
  if (n == 0) throw std::invalid_argument("sea_collar_counts: n must be >= 1");
  if (n == 1) return {1};
  if (n == 2) return {1, 1};
  const double N = static_cast<double>(n);
  const double area = 4.0 * pi / N;           // A_reg
  const double theta_cap = cap_colatitude(1.0, N);  // eq. 3
  // eq. 4: collars of about the regions' side sqrt(A_reg) in height.
  const double n_col_ideal = (pi - 2.0 * theta_cap) / std::sqrt(area);
  const auto n_col = static_cast<std::size_t>(std::max(1.0, std::round(n_col_ideal)));
  const double height = (pi - 2.0 * theta_cap) / static_cast<double>(n_col);
  std::vector<std::size_t> counts{1};
  // eqs. 5-9: the ideal number of regions in each collar, rounded with the discrepancy
  // carried on so that the total stays n.
  double carry = 0.0;
  std::size_t used = 1;
  for (std::size_t i = 0; i < n_col; ++i) {
    const double t0 = theta_cap + static_cast<double>(i) * height;
    const double t1 = t0 + height;
    const double ideal =
        4.0 * pi * (std::pow(std::sin(t1 / 2), 2) - std::pow(std::sin(t0 / 2), 2)) / area;
    double m = std::round(ideal + carry);
    if (i + 1 == n_col) m = static_cast<double>(n - 1 - used);  // the rest (carry ~ 0)
    m = std::max(m, 1.0);
    carry += ideal - m;
    counts.push_back(static_cast<std::size_t>(m));
    used += static_cast<std::size_t>(m);
  }
  counts.push_back(1);
  return counts;
}

std::vector<Vec3> sea_unit_sphere(std::size_t n, double stretch_a, double stretch_b) {
  if (n == 0) throw std::invalid_argument("sea_unit_sphere: n must be >= 1");
  // No partition with a collar exists below 5 points: the regular arrangements.
  if (n == 1) return {Vec3{0, 0, 1}};
  if (n == 2) return {Vec3{0, 0, 1}, Vec3{0, 0, -1}};
  if (n == 3) {
    const double c = std::sqrt(3.0) / 2;
    return {Vec3{1, 0, 0}, Vec3{-0.5, c, 0}, Vec3{-0.5, -c, 0}};
  }
  if (n == 4) {
    const double s = 1.0 / std::sqrt(3.0);
    return {Vec3{s, s, s}, Vec3{s, -s, -s}, Vec3{-s, s, -s}, Vec3{-s, -s, s}};
  }
  const std::vector<std::size_t> counts = sea_collar_counts(n);
  const double N = static_cast<double>(n);
  const double sqrt_n = std::sqrt(N);
  constexpr double golden = 0.6180339887498949;
  std::vector<Vec3> points;
  points.reserve(n);
  points.push_back(Vec3{0, 0, 1});
  std::size_t cumulative = 1;
  for (std::size_t i = 1; i + 1 < counts.size(); ++i) {
    // eq. 10: the collars' boundaries moved so that each holds exactly its regions' area.
    const double t0 = cap_colatitude(static_cast<double>(cumulative), N);
    cumulative += counts[i];
    const double t1 = cap_colatitude(static_cast<double>(cumulative), N);
    double theta = 0.5 * (t0 + t1);
    // eq. 11: the stretch. Equal-area regions near the poles are wider in longitude than in
    // latitude; moving the collars' colatitudes away from the poles (most for the polar-most
    // collars, decaying over ~ b pi / sqrt(N)) makes the nearest-neighbour spacing isotropic.
    const double half = pi / 2;
    theta += (half - theta) * stretch_a / sqrt_n *
             std::exp(-(half - std::abs(half - theta)) * sqrt_n / (pi * stretch_b));
    const double st = std::sin(theta), ct = std::cos(theta);
    const double m = static_cast<double>(counts[i]);
    const double offset = std::fmod(static_cast<double>(i) * golden, 1.0);
    for (std::size_t j = 0; j < counts[i]; ++j) {
      const double phi = 2.0 * pi * (static_cast<double>(j) + offset) / m;
      points.push_back(Vec3{st * std::cos(phi), st * std::sin(phi), ct});
    }
  }
  points.push_back(Vec3{0, 0, -1});
  return points;
}

std::array<double, 9> random_rotation(double u1, double u2, double u3) {
  // Shoemake (1992), "Uniform random rotations", Graphics Gems III: a uniform unit quaternion.
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double x = a * std::sin(2 * pi * u2), y = a * std::cos(2 * pi * u2);
  const double z = b * std::sin(2 * pi * u3), w = b * std::cos(2 * pi * u3);
  return {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
          2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
          2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
}

}  // namespace sph::icgen
