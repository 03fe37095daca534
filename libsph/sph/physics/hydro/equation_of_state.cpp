#include "sph/physics/hydro/equation_of_state.hpp"

#include <algorithm>
#include <utility>

namespace sph::physics {

void update_equation_of_state(Particles& p, const eos::Materials& materials,
                              bool track_peak_pressure) {
  const bool track = track_peak_pressure;
  const bool first = track && !p.has(Field::peak_pressure);
  if (first) p.require(Field::peak_pressure);
  const std::span<double> peak = track ? p.real(Field::peak_pressure) : std::span<double>{};
  const auto rho = std::as_const(p).real(Field::density);
  const auto u = std::as_const(p).real(Field::internal_energy);
  const auto mat = std::as_const(p).integer(Field::material_id);
  auto P = p.real(Field::pressure);
  auto c = p.real(Field::sound_speed);
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const eos::EosState s = materials.state(mat[i], rho[i], u[i]);
    P[i] = s.P;
    c[i] = s.c;
    if (track) peak[i] = first ? s.P : std::max(peak[i], s.P);
  }
}

}  // namespace sph::physics
