#include "sph/icgen/lattice.hpp"

#include <cmath>
#include <stdexcept>

namespace sph::icgen {

std::vector<std::array<double, 3>> cubic_lattice(const LatticeSpec& s) {
  std::array<std::size_t, 3> n{};
  for (std::size_t c = 0; c < 3; ++c) n[c] = s.cells[c] > 0 ? s.cells[c] : 1;
  std::vector<std::array<double, 3>> out;
  out.reserve(n[0] * n[1] * n[2]);
  auto coord = [&](std::size_t c, std::size_t i) {
    return s.cells[c] > 0 ? s.lo[c] + (static_cast<double>(i) + 0.5) * s.spacing : s.lo[c];
  };
  for (std::size_t i = 0; i < n[0]; ++i)
    for (std::size_t j = 0; j < n[1]; ++j)
      for (std::size_t k = 0; k < n[2]; ++k) out.push_back({coord(0, i), coord(1, j), coord(2, k)});
  return out;
}

std::vector<std::array<double, 3>> fcc_lattice(const LatticeSpec& s) {
  for (std::size_t c = 0; c < 3; ++c)
    if (s.cells[c] == 0) throw std::invalid_argument("fcc_lattice: every axis needs cells > 0");
  static constexpr double basis[4][3] = {
      {0.25, 0.25, 0.25}, {0.75, 0.75, 0.25}, {0.75, 0.25, 0.75}, {0.25, 0.75, 0.75}};
  std::vector<std::array<double, 3>> out;
  out.reserve(4 * s.cells[0] * s.cells[1] * s.cells[2]);
  for (std::size_t i = 0; i < s.cells[0]; ++i)
    for (std::size_t j = 0; j < s.cells[1]; ++j)
      for (std::size_t k = 0; k < s.cells[2]; ++k)
        for (const auto& b : basis)
          out.push_back({s.lo[0] + (static_cast<double>(i) + b[0]) * s.spacing,
                         s.lo[1] + (static_cast<double>(j) + b[1]) * s.spacing,
                         s.lo[2] + (static_cast<double>(k) + b[2]) * s.spacing});
  return out;
}

double cubic_number_density(const LatticeSpec& s) {
  int d = 0;
  for (std::size_t c = 0; c < 3; ++c) d += s.cells[c] > 0 ? 1 : 0;
  return 1.0 / std::pow(s.spacing, d);
}

double fcc_number_density(const LatticeSpec& s) { return 4.0 / std::pow(s.spacing, 3); }

}  // namespace sph::icgen
