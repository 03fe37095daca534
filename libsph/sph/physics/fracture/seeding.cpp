#include "sph/physics/fracture/seeding.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/physics/fracture/flaws.hpp"

namespace sph::physics::fracture {

std::uint64_t material_seed(std::int64_t seed, std::int64_t material_id) {
  std::uint64_t z =
      static_cast<std::uint64_t>(seed) * 1000u + static_cast<std::uint64_t>(material_id);
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::size_t seed_flaws_by_material(Particles& p, const eos::Materials& materials, std::int64_t seed,
                                   const std::string& where) {
  p.require(Field::flaw_count);
  p.require(Field::first_flaw_index);
  p.require(Field::activation_thresholds);
  const std::size_t n = p.size();
  const auto mat = std::as_const(p).integer(Field::material_id);
  const auto id = std::as_const(p).integer(Field::particle_id);
  const auto mass = std::as_const(p).real(Field::mass);
  const std::span<const double> density =
      p.has(Field::density) ? std::as_const(p).real(Field::density) : std::span<const double>{};
  auto count = p.integer(Field::flaw_count);
  auto first = p.integer(Field::first_flaw_index);
  std::fill(count.begin(), count.end(), 0);
  std::fill(first.begin(), first.end(), 0);

  // Particles in ascending ID, grouped by material: the draw does not depend on file order.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return mat[a] != mat[b] ? mat[a] < mat[b] : id[a] < id[b];
  });
  std::vector<double> pool;
  for (std::size_t lo = 0; lo < n;) {
    std::size_t hi = lo;
    while (hi < n && mat[order[hi]] == mat[order[lo]]) ++hi;
    const std::int64_t material_id = mat[order[lo]];
    const eos::SolidParams s =
        materials.has(material_id) ? materials.material(material_id).solid : eos::SolidParams{};
    const bool has_k = std::isfinite(s.weibull_k), has_m = std::isfinite(s.weibull_m);
    if (s.is_solid() && has_k != has_m)
      throw InputError(where, "material " + std::to_string(material_id) + " (" +
                                  materials.material(material_id).name + ") has weibull_" +
                                  (has_k ? "k" : "m") + " but no weibull_" + (has_k ? "m" : "k") +
                                  ": its flaws need both");
    const bool brittle = s.is_solid() && has_k && has_m;
    if (brittle) {
      const double rho_ref = materials.material(material_id).rho_ref;
      std::vector<double> volume(hi - lo);
      for (std::size_t k = lo; k < hi; ++k) {
        const std::size_t i = order[k];
        const double rho = !density.empty() && density[i] > 0 ? density[i] : rho_ref;
        if (!(rho > 0) || !std::isfinite(rho))
          throw InputError(where, "particle " + std::to_string(id[i]) + " (material " +
                                      std::to_string(material_id) +
                                      ") has no density to give its flaws a volume");
        volume[k - lo] = mass[i] / rho;
      }
      const Flaws f =
          seed_flaws(volume, s.weibull_k, s.weibull_m, material_seed(seed, material_id));
      const std::vector<std::size_t> offsets = flaw_offsets(f.count);
      const auto base = static_cast<std::int64_t>(pool.size());
      for (std::size_t k = lo; k < hi; ++k) {
        const std::size_t i = order[k];
        count[i] = f.count[k - lo];
        first[i] = base + static_cast<std::int64_t>(offsets[k - lo]);
      }
      pool.insert(pool.end(), f.thresholds.begin(), f.thresholds.end());
    }
    lo = hi;
  }
  const std::size_t total = pool.size();
  p.assign_pool(Field::activation_thresholds, std::move(pool));
  return total;
}

}  // namespace sph::physics::fracture
