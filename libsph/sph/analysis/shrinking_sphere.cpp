#include "sph/analysis/shrinking_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sph::analysis {

std::array<double, 3> shrinking_sphere_centre(const Particles& p,
                                              std::span<const std::uint32_t> members,
                                              std::size_t min_count) {
  const auto m = p.real(Field::mass);
  const auto x = p.vec(Field::position);
  std::vector<std::uint32_t> inside(members.begin(), members.end());
  auto centre_of_mass = [&](const std::vector<std::uint32_t>& set) {
    double M = 0, s[3] = {0, 0, 0};
    for (std::uint32_t i : set) {
      M += m[i];
      for (int c = 0; c < 3; ++c) s[c] += m[i] * x[c][i];
    }
    return std::array<double, 3>{s[0] / M, s[1] / M, s[2] / M};
  };
  std::array<double, 3> centre = centre_of_mass(inside);
  auto dist2 = [&](std::uint32_t i, const std::array<double, 3>& c) {
    const double dx = x.x[i] - c[0], dy = x.y[i] - c[1], dz = x.z[i] - c[2];
    return dx * dx + dy * dy + dz * dz;
  };
  double r2 = 0;
  for (std::uint32_t i : inside) r2 = std::max(r2, dist2(i, centre));
  const std::size_t stop = std::max(min_count, members.size() / 100);
  std::vector<std::uint32_t> next;
  while (inside.size() > stop) {
    r2 *= 0.975 * 0.975;
    next.clear();
    for (std::uint32_t i : inside)
      if (dist2(i, centre) < r2) next.push_back(i);
    if (next.size() < stop || next.empty()) break;
    inside.swap(next);
    centre = centre_of_mass(inside);
  }
  return centre;
}

}  // namespace sph::analysis
