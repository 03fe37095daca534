#include "sph/core/sfc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace sph {
namespace {
// Spread the low 21 bits of v so that two zero bits separate each (the classic "magic
// numbers" bit interleave).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

BoundingBox bounding_box(ConstVec3Span position) {
  BoundingBox b;
  for (int c = 0; c < 3; ++c) {
    b.lo[c] = std::numeric_limits<double>::infinity();
    b.hi[c] = -std::numeric_limits<double>::infinity();
  }
  const std::size_t n = position.x.size();
  for (int c = 0; c < 3; ++c) {
    double lo = b.lo[c], hi = b.hi[c];
    const auto p = position[c];
#pragma omp parallel for reduction(min : lo) reduction(max : hi)
    for (std::size_t i = 0; i < n; ++i) {
      lo = std::min(lo, p[i]);
      hi = std::max(hi, p[i]);
    }
    b.lo[c] = lo;
    b.hi[c] = hi;
  }
  if (n == 0) b = BoundingBox{};
  return b;
}

std::uint64_t morton_key(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz) {
  return spread_bits(ix) << 2 | spread_bits(iy) << 1 | spread_bits(iz);
}

std::vector<std::uint64_t> morton_keys(ConstVec3Span position, const BoundingBox& box) {
  const std::size_t n = position.x.size();
  double extent = 0;
  for (int c = 0; c < 3; ++c) extent = std::max(extent, box.hi[c] - box.lo[c]);
  const double cells = static_cast<double>(1u << morton_bits);
  const double scale = extent > 0 ? (cells - 1) / extent : 0.0;
  std::vector<std::uint64_t> keys(n);
#pragma omp parallel for
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::uint32_t, 3> q{};
    for (int c = 0; c < 3; ++c) {
      const double s = std::clamp((position[c][i] - box.lo[c]) * scale, 0.0, cells - 1);
      q[c] = static_cast<std::uint32_t>(s);
    }
    keys[i] = morton_key(q[0], q[1], q[2]);
  }
  return keys;
}

std::vector<std::size_t> morton_order(ConstVec3Span position) {
  const auto keys = morton_keys(position, bounding_box(position));
  const std::size_t n = keys.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Particles are re-sorted every step and have barely moved: often already in order.
  if (std::is_sorted(keys.begin(), keys.end())) return order;
  // LSD radix sort of (key, index) pairs, 11 bits per pass (6 passes cover 63 bits); each
  // pass is stable, so the result equals a stable comparison sort. Passes whose digit is the
  // same for every key are skipped.
  constexpr int bits = 11;
  constexpr std::size_t buckets = std::size_t{1} << bits;
  std::vector<std::uint64_t> k0(keys), k1(n);
  std::vector<std::size_t> o1(n);
  std::vector<std::size_t> count(buckets);
  for (int shift = 0; shift < 3 * morton_bits; shift += bits) {
    std::fill(count.begin(), count.end(), std::size_t{0});
    for (std::size_t i = 0; i < n; ++i) ++count[(k0[i] >> shift) & (buckets - 1)];
    if (count[(k0[0] >> shift) & (buckets - 1)] == n) continue;
    std::size_t sum = 0;
    for (auto& c : count) sum += std::exchange(c, sum);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t d = count[(k0[i] >> shift) & (buckets - 1)]++;
      k1[d] = k0[i];
      o1[d] = order[i];
    }
    k0.swap(k1);
    order.swap(o1);
  }
  return order;
}

std::vector<std::size_t> sort_by_morton(Particles& particles) {
  auto order = morton_order(std::as_const(particles).vec(Field::position));
  bool identity = true;
  for (std::size_t i = 0; i < order.size() && identity; ++i) identity = order[i] == i;
  if (!identity) particles.permute(order);
  return order;
}

}  // namespace sph
