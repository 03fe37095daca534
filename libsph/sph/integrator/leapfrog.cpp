#include "sph/integrator/leapfrog.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sph::integrator {
namespace {

// to = from + rate dt/2 (clamped at 0 for non-negative quantities), every component.
void half_kick(Particles& p, const Evolution& e, Field from, Field to, double half) {
  const std::size_t n = p.size();
  for (int c = 0; c < component_count(info(e.value).kind); ++c) {
    const auto q = std::as_const(p).component(from, c);
    const auto r = std::as_const(p).component(e.rate, c);
    auto out = p.component(to, c);
    const bool clamp = e.non_negative;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const double k = q[i] + half * r[i];
      out[i] = clamp ? std::max(0.0, k) : k;
    }
  }
}

}  // namespace

bool Leapfrog::kicked(const Evolution& e) const {
  return e.half != Field::count_ &&
         std::find(evolved_.begin(), evolved_.end(), e.value) != evolved_.end();
}

void Leapfrog::kick_drift(Particles& p, double dt) const {
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
  for (const Evolution& e : evolved_quantities())
    if (kicked(e)) half_kick(p, e, e.value, e.half, half);
  // Drift the values without a half-step copy by their rate's: x += v_half dt.
  for (const Evolution& e : evolved_quantities()) {
    if (e.half != Field::count_) continue;
    const Field rate_half = evolution_of(e.rate)->half;
    for (int c = 0; c < component_count(info(e.value).kind); ++c) {
      auto x = p.component(e.value, c);
      const auto vh = std::as_const(p).component(rate_half, c);
      const bool wrap = e.value == Field::position && boundary_.periodic[c];
      const double L = boundary_.length[c];
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += dt * vh[i];
        if (wrap) x[i] -= L * std::floor(x[i] / L);
      }
    }
  }
  // Predict the values at the step's end, for the derivatives there.
  for (const Evolution& e : evolved_quantities())
    if (kicked(e)) half_kick(p, e, e.half, e.value, half);
}

void Leapfrog::final_kick(Particles& p, double dt) const {
  for (const Evolution& e : evolved_quantities())
    if (kicked(e)) half_kick(p, e, e.half, e.value, 0.5 * dt);
}

}  // namespace sph::integrator
