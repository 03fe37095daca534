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

namespace {

// Every particle of the draw, local or gathered from the ranks: material, ID, mass and
// density (NaN where the particles carry none), and which of them are this rank's (their
// local index, or -1).
struct Draw {
  std::vector<std::int64_t> material, id;
  std::vector<double> mass, density;
  std::vector<std::int64_t> local;
};

Draw everyone(const Particles& p, const parallel::Communicator& comm) {
  const std::size_t n = p.size();
  std::vector<double> density(n, std::nan(""));
  if (p.has(Field::density)) {
    const auto rho = p.real(Field::density);
    density.assign(rho.begin(), rho.end());
  }
  Draw d{comm.gather_all(p.integer(Field::material_id)),
         comm.gather_all(p.integer(Field::particle_id)),
         comm.gather_all(p.real(Field::mass)),
         comm.gather_all(std::span<const double>(density)),
         {}};
  d.local.assign(d.id.size(), -1);
  const auto before = static_cast<std::size_t>(comm.sum_before(static_cast<std::int64_t>(n)));
  for (std::size_t i = 0; i < n; ++i) d.local[before + i] = static_cast<std::int64_t>(i);
  return d;
}

}  // namespace

std::size_t seed_flaws_by_material(Particles& p, const eos::Materials& materials, std::int64_t seed,
                                   const std::string& where, const parallel::Communicator& comm) {
  p.require(Field::flaw_count);
  p.require(Field::first_flaw_index);
  p.require(Field::activation_thresholds);
  const Draw d = everyone(p, comm);
  const std::size_t n = d.id.size();
  auto count = p.integer(Field::flaw_count);
  auto first = p.integer(Field::first_flaw_index);
  std::fill(count.begin(), count.end(), 0);
  std::fill(first.begin(), first.end(), 0);

  // Particles in ascending ID, grouped by material: the draw does not depend on file order
  // (nor on the ranks that hold the particles).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return d.material[a] != d.material[b] ? d.material[a] < d.material[b] : d.id[a] < d.id[b];
  });
  std::vector<double> pool;
  std::size_t total = 0;
  for (std::size_t lo = 0; lo < n;) {
    std::size_t hi = lo;
    while (hi < n && d.material[order[hi]] == d.material[order[lo]]) ++hi;
    const std::int64_t material_id = d.material[order[lo]];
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
        const std::size_t j = order[k];
        const double rho = d.density[j] > 0 ? d.density[j] : rho_ref;
        if (!(rho > 0) || !std::isfinite(rho))
          throw InputError(where, "particle " + std::to_string(d.id[j]) + " (material " +
                                      std::to_string(material_id) +
                                      ") has no density to give its flaws a volume");
        volume[k - lo] = d.mass[j] / rho;
      }
      const Flaws f =
          seed_flaws(volume, s.weibull_k, s.weibull_m, material_seed(seed, material_id));
      const std::vector<std::size_t> offsets = flaw_offsets(f.count);
      for (std::size_t k = lo; k < hi; ++k) {
        const std::int64_t i = d.local[order[k]];
        if (i < 0) continue;  // another rank's
        const auto at = static_cast<std::size_t>(i);
        count[at] = f.count[k - lo];
        first[at] = static_cast<std::int64_t>(pool.size());
        const auto from = f.thresholds.begin() + static_cast<std::ptrdiff_t>(offsets[k - lo]);
        pool.insert(pool.end(), from, from + f.count[k - lo]);
      }
      total += f.thresholds.size();
    }
    lo = hi;
  }
  p.assign_pool(Field::activation_thresholds, std::move(pool));
  return total;
}

}  // namespace sph::physics::fracture
