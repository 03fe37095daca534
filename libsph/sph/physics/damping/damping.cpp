#include "sph/physics/damping/damping.hpp"

#include <algorithm>
#include <utility>

namespace sph::physics {

void apply_damping(Particles& p, const scene::DampingConfig& config,
                   std::span<const std::uint8_t> active) {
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
    // conserves linear momentum exactly. The sums run in index order on one thread, so they do
    // not depend on the thread count.
    const auto m = p.real(Field::mass);
    double M = 0, c[2] = {0, 0}, V[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      M += m[i];
      c[0] += m[i] * x.x[i];
      c[1] += m[i] * x.y[i];
      V[0] += m[i] * v.x[i];
      V[1] += m[i] * v.y[i];
      V[2] += m[i] * v.z[i];
    }
    for (double& ck : c) ck /= M;
    for (double& Vk : V) Vk /= M;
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
