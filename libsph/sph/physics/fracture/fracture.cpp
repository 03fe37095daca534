#include "sph/physics/fracture/fracture.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "sph/physics/fracture/damage.hpp"
#include "sph/physics/strength/pair_terms.hpp"
#include "sph/physics/strength/tensor.hpp"

namespace sph::physics {

void damage_pressure(Particles& p) {
  auto P = p.real(Field::pressure);
  const auto D = std::as_const(p).real(Field::damage);
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (P[i] < 0) P[i] *= 1.0 - D[i];
}

FractureStats compute_fracture(Particles& p, const SolidMaterials& solids,
                               const StrengthConfig& strength, const FractureConfig& config,
                               double kernel_gamma, std::span<const std::uint8_t> active,
                               std::span<double> damage_dt) {
  const Particles& cp = p;
  const std::size_t n = p.size();
  if (!active.empty() && active.size() != n)
    throw std::invalid_argument(
        "compute_fracture: the active mask must have one entry per particle");
  if (!damage_dt.empty() && damage_dt.size() != n)
    throw std::invalid_argument("compute_fracture: one damage time step per particle");
  const auto rho = cp.real(Field::density);
  const auto P = cp.real(Field::pressure);
  const auto c = cp.real(Field::sound_speed);
  const auto h = cp.real(Field::smoothing_length);
  const auto mat = cp.integer(Field::material_id);
  const auto D = cp.real(Field::damage);
  const auto d = cp.real(Field::damage_cuberoot);
  const auto count = cp.integer(Field::flaw_count);
  const auto first = cp.integer(Field::first_flaw_index);
  const auto pool = cp.pool(Field::activation_thresholds);
  auto n_act = p.integer(Field::active_flaw_count);
  auto rate = p.real(Field::damage_cuberoot_rate);
  const TensorSpans S(p, Field::deviatoric_stress);
  constexpr double never = std::numeric_limits<double>::infinity();
  std::size_t damaging = 0;
#pragma omp parallel for schedule(static) reduction(+ : damaging)
  for (std::size_t i = 0; i < n; ++i) {
    if (!active.empty() && !active[i]) continue;
    rate[i] = 0.0;
    if (!damage_dt.empty()) damage_dt[i] = never;
    const SolidEntry& e = solids[mat[i]];
    if (!e.solid || count[i] <= 0) continue;
    // Young's modulus from the EOS's bulk modulus K = rho c^2 and the shear modulus.
    const double E = fracture::young_modulus(rho[i] * c[i] * c[i], e.shear_modulus);
    if (!(E > 0)) continue;
    Eigen::Matrix3d sigma = stress_damage_factor(strength.yield_model, D[i]) * S.get(i);
    sigma.diagonal().array() -= P[i];
    const double eps = fracture::local_tensile_strain(sigma, E, D[i]);
    const std::span<const double> thresholds =
        pool.subspan(static_cast<std::size_t>(first[i]), static_cast<std::size_t>(count[i]));
    n_act[i] = std::max(n_act[i], fracture::active_flaws(thresholds, eps));
    const double d_cap = std::cbrt(fracture::damage_cap(n_act[i], count[i]));
    if (!(d[i] < d_cap)) continue;
    const double c_long = longitudinal_sound_speed(c[i], (1.0 - D[i]) * e.shear_modulus, rho[i]);
    rate[i] = fracture::damage_cuberoot_rate(n_act[i], fracture::crack_speed(c_long),
                                             kernel_gamma * h[i]);
    if (!damage_dt.empty()) damage_dt[i] = config.damage_change / rate[i];
    ++damaging;
  }
  return {damaging};
}

void limit_damage(Particles& p, Field cuberoot, std::span<const std::uint8_t> selected) {
  auto d = p.real(cuberoot);
  const bool value = cuberoot == Field::damage_cuberoot;
  const std::span<double> D = value ? p.real(Field::damage) : std::span<double>{};
  const auto count = std::as_const(p).integer(Field::flaw_count);
  const auto n_act = std::as_const(p).integer(Field::active_flaw_count);
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!selected.empty() && !selected[i]) continue;
    const double cap = std::cbrt(fracture::damage_cap(n_act[i], count[i]));
    d[i] = std::clamp(d[i], 0.0, cap);
    if (value) D[i] = d[i] * d[i] * d[i];
  }
}

}  // namespace sph::physics
