#include "sph/physics/damping/damping.hpp"

#include <algorithm>
#include <utility>

namespace sph::physics {

void apply_damping(Particles& p, const scene::DampingConfig& config,
                   std::span<const std::uint8_t> active) {
  const double k = 1.0 / config.timescale;
  auto a = p.vec(Field::acceleration);
  const auto v = std::as_const(p).vec(Field::velocity);
  const std::size_t n = p.size();
  for (int c = 0; c < 3; ++c) {
    auto ac = a[c];
    const auto vc = v[c];
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (active.empty() || active[i]) ac[i] -= k * vc[i];
  }
  if (config.hold_internal_energy && p.has(Field::internal_energy_rate)) {
    auto du = p.real(Field::internal_energy_rate);
    for (std::size_t i = 0; i < n; ++i)
      if (active.empty() || active[i]) du[i] = 0.0;
  }
}

}  // namespace sph::physics
