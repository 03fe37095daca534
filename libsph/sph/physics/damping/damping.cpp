#include "sph/physics/damping/damping.hpp"

#include <algorithm>
#include <array>
#include <utility>

#include "sph/parallel/exact_sum.hpp"

namespace sph::physics {

void apply_damping(Particles& p, const scene::DampingConfig& config,
                   std::span<const std::uint8_t> active, std::span<const std::uint8_t> counted,
                   const parallel::Communicator& comm) {
  const double k = 1.0 / config.timescale, omega = config.angular_velocity;
  auto a = p.vec(Field::acceleration);
  const auto v = std::as_const(p).vec(Field::velocity);
  const auto x = std::as_const(p).vec(Field::position);
  const std::size_t n = p.size();
  if (omega == 0) {
    for (int c = 0; c < 3; ++c) {
      auto ac = a[c];
      const auto vc = v[c];
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (active.empty() || active[i]) ac[i] -= k * vc[i];
    }
  } else {
    // Relative to the solid-body rotation about the centre of mass, carried with the centre of
    // mass's velocity: v_rot = V + Omega z x (r - c). Damping towards a rotation about a fixed
    // point instead makes the centre of mass spiral out: with zeta = c_x + i c_y,
    // zeta'' = -(zeta' - i Omega zeta) / tau has a root of positive real part. This target
    // conserves linear momentum exactly. The sums are exact (parallel/exact_sum.hpp) over the
    // particles `counted` marks, summed over the ranks: they depend on neither the thread nor
    // the rank count.
    const auto m = p.real(Field::mass);
    std::array<parallel::ExactSum, 6> sums;  // M, M c_x, M c_y, M V_x, M V_y, M V_z
    for (std::size_t i = 0; i < n; ++i) {
      if (!counted.empty() && !counted[i]) continue;
      sums[0].add(m[i]);
      sums[1].add(m[i] * x.x[i]);
      sums[2].add(m[i] * x.y[i]);
      sums[3].add(m[i] * v.x[i]);
      sums[4].add(m[i] * v.y[i]);
      sums[5].add(m[i] * v.z[i]);
    }
    for (parallel::ExactSum& s : sums) comm.sum(s);
    const double M = sums[0].value();
    const double c[2] = {sums[1].value() / M, sums[2].value() / M};
    const double V[3] = {sums[3].value() / M, sums[4].value() / M, sums[5].value() / M};
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!active.empty() && !active[i]) continue;
      a.x[i] -= k * (v.x[i] - V[0] + omega * (x.y[i] - c[1]));
      a.y[i] -= k * (v.y[i] - V[1] - omega * (x.x[i] - c[0]));
      a.z[i] -= k * (v.z[i] - V[2]);
    }
  }
  if (config.hold_internal_energy && p.has(Field::internal_energy_rate)) {
    auto du = p.real(Field::internal_energy_rate);
    for (std::size_t i = 0; i < n; ++i)
      if (active.empty() || active[i]) du[i] = 0.0;
  }
}

}  // namespace sph::physics
