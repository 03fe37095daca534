#include "sph/core/particles.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace sph {
namespace {

template <class T>
void apply_permutation(std::vector<T>& v, std::span<const std::size_t> order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) tmp[i] = v[order[i]];
  v.swap(tmp);
}
}  // namespace

void Particles::check(Field f, FieldKind kind) const {
  const FieldInfo& fi = info(f);
  if (!allocated_[index(f)])
    throw std::logic_error("particle field '" + std::string(fi.name) + "' is not allocated");
  if (fi.kind != kind)
    throw std::logic_error("particle field '" + std::string(fi.name) + "' accessed as wrong kind");
}

// Pools (component_count 0, not integer) are skipped by resize, permute and select: only
// their index fields, ordinary integer fields, follow the particles.
void Particles::resize(std::size_t n) {
  for (Field f : fields()) {
    Storage& s = storage_[index(f)];
    const FieldKind k = info(f).kind;
    if (k == FieldKind::integer) s.integer.resize(n, 0);
    for (int c = 0; c < component_count(k); ++c) s.real[c].resize(n, 0.0);
  }
  size_ = n;
}

void Particles::require(Field f) {
  if (allocated_[index(f)]) return;
  const FieldKind k = info(f).kind;
  if (k == FieldKind::pool) {  // empty; its index fields zero: no particle has entries
    const PoolIndex ix = pool_index_of(f);
    require(ix.first);
    require(ix.count);
  }
  allocated_[index(f)] = true;
  Storage& s = storage_[index(f)];
  if (k == FieldKind::integer) s.integer.assign(size_, 0);
  if (k == FieldKind::pool) s.real[0].clear();
  for (int c = 0; c < component_count(k); ++c) s.real[c].assign(size_, 0.0);
}

void Particles::release(Field f) {
  allocated_[index(f)] = false;
  storage_[index(f)] = Storage{};
}

std::vector<Field> Particles::fields() const {
  std::vector<Field> out;
  for (std::size_t i = 0; i < field_count; ++i)
    if (allocated_[i]) out.push_back(static_cast<Field>(i));
  return out;
}

std::span<double> Particles::real(Field f) {
  check(f, FieldKind::real);
  return storage_[index(f)].real[0];
}
std::span<const double> Particles::real(Field f) const {
  check(f, FieldKind::real);
  return storage_[index(f)].real[0];
}
Vec3Span Particles::vec(Field f) {
  check(f, FieldKind::vector3);
  auto& r = storage_[index(f)].real;
  return {r[0], r[1], r[2]};
}
ConstVec3Span Particles::vec(Field f) const {
  check(f, FieldKind::vector3);
  const auto& r = storage_[index(f)].real;
  return {r[0], r[1], r[2]};
}
std::span<double> Particles::component(Field f, int c) {
  (void)std::as_const(*this).component(f, c);  // the checks
  return storage_[index(f)].real[static_cast<std::size_t>(c)];
}
std::span<const double> Particles::component(Field f, int c) const {
  const FieldInfo& fi = info(f);
  if (!allocated_[index(f)])
    throw std::logic_error("particle field '" + std::string(fi.name) + "' is not allocated");
  if (c < 0 || c >= component_count(fi.kind))
    throw std::logic_error("particle field '" + std::string(fi.name) + "' has no component " +
                           std::to_string(c));
  return storage_[index(f)].real[static_cast<std::size_t>(c)];
}
std::span<std::int64_t> Particles::integer(Field f) {
  check(f, FieldKind::integer);
  return storage_[index(f)].integer;
}
std::span<const std::int64_t> Particles::integer(Field f) const {
  check(f, FieldKind::integer);
  return storage_[index(f)].integer;
}
std::span<double> Particles::pool(Field f) {
  check(f, FieldKind::pool);
  return storage_[index(f)].real[0];
}
std::span<const double> Particles::pool(Field f) const {
  check(f, FieldKind::pool);
  return storage_[index(f)].real[0];
}
void Particles::assign_pool(Field f, std::vector<double> values) {
  if (info(f).kind != FieldKind::pool)
    throw std::logic_error("particle field '" + std::string(info(f).name) + "' is not a pool");
  require(f);
  storage_[index(f)].real[0] = std::move(values);
}

void Particles::permute(std::span<const std::size_t> order) {
  if (order.size() != size_) throw std::logic_error("Particles::permute: order has wrong length");
  std::vector<double> tmp_real;
  std::vector<std::int64_t> tmp_int;
  for (Field f : fields()) {
    Storage& s = storage_[index(f)];
    const FieldKind k = info(f).kind;
    if (k == FieldKind::integer) apply_permutation(s.integer, order, tmp_int);
    for (int c = 0; c < component_count(k); ++c) apply_permutation(s.real[c], order, tmp_real);
  }
}

void Particles::append(const Particles& other) {
  if (&other == this) {
    const Particles copy = other;
    append(copy);
    return;
  }
  const std::size_t n0 = size_;
  for (Field f : other.fields()) require(f);
  resize(n0 + other.size());
  for (Field f : other.fields()) {
    Storage& s = storage_[index(f)];
    const Storage& o = other.storage_[index(f)];
    const FieldKind k = info(f).kind;
    if (k == FieldKind::integer)
      std::copy(o.integer.begin(), o.integer.end(), s.integer.begin() + n0);
    for (int c = 0; c < component_count(k); ++c)
      std::copy(o.real[c].begin(), o.real[c].end(), s.real[c].begin() + n0);
  }
  // Pools: `other`'s entries go after this pool's, its particles' first indices with them.
  for (Field f : fields()) {
    if (info(f).kind != FieldKind::pool) continue;
    const PoolIndex ix = pool_index_of(f);
    auto& first = storage_[index(ix.first)].integer;
    auto& count = storage_[index(ix.count)].integer;
    if (!other.has(f)) {  // the appended particles have no entries in this pool
      std::fill(first.begin() + static_cast<std::ptrdiff_t>(n0), first.end(), 0);
      std::fill(count.begin() + static_cast<std::ptrdiff_t>(n0), count.end(), 0);
      continue;
    }
    auto& values = storage_[index(f)].real[0];
    const auto offset = static_cast<std::int64_t>(values.size());
    const auto& appended = other.storage_[index(f)].real[0];
    values.insert(values.end(), appended.begin(), appended.end());
    for (std::size_t i = n0; i < size_; ++i) first[i] += offset;
  }
}

void Particles::select(std::span<const std::uint8_t> keep) {
  if (keep.size() != size_) throw std::logic_error("Particles::select: mask has wrong length");
  std::vector<std::size_t> order;
  order.reserve(size_);
  for (std::size_t i = 0; i < size_; ++i)
    if (keep[i]) order.push_back(i);
  for (Field f : fields()) {
    Storage& s = storage_[index(f)];
    const FieldKind k = info(f).kind;
    if (k == FieldKind::integer) {
      for (std::size_t i = 0; i < order.size(); ++i) s.integer[i] = s.integer[order[i]];
      s.integer.resize(order.size());
    }
    for (int c = 0; c < component_count(k); ++c) {
      for (std::size_t i = 0; i < order.size(); ++i) s.real[c][i] = s.real[c][order[i]];
      s.real[c].resize(order.size());
    }
  }
  size_ = order.size();
}

void Particles::compact_pools() {
  for (Field f : fields()) {
    if (info(f).kind != FieldKind::pool) continue;
    const PoolIndex ix = pool_index_of(f);
    auto first = integer(ix.first);
    const auto count = std::as_const(*this).integer(ix.count);
    const std::vector<double>& old = storage_[index(f)].real[0];
    std::vector<double> packed;
    for (std::size_t i = 0; i < size_; ++i) {
      const auto at = static_cast<std::size_t>(first[i]);
      first[i] = static_cast<std::int64_t>(packed.size());
      if (count[i] <= 0) continue;
      packed.insert(
          packed.end(), old.begin() + static_cast<std::ptrdiff_t>(at),
          old.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(count[i])));
    }
    storage_[index(f)].real[0] = std::move(packed);
  }
}

std::size_t Particles::bytes_per_particle() const {
  std::size_t bytes = 0;
  for (Field f : fields()) {
    const FieldKind k = info(f).kind;
    if (k == FieldKind::pool) continue;
    bytes += k == FieldKind::integer ? sizeof(std::int64_t) : component_count(k) * sizeof(double);
  }
  return bytes;
}

std::size_t Particles::pool_bytes() const {
  std::size_t bytes = 0;
  for (Field f : fields())
    if (info(f).kind == FieldKind::pool)
      bytes += storage_[index(f)].real[0].size() * sizeof(double);
  return bytes;
}

double mass_weighted_mean(const Particles& p, Field f) {
  const auto m = p.real(Field::mass);
  const auto v = p.real(f);
  double mv = 0, mt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mv += m[i] * v[i];
    mt += m[i];
  }
  return mt > 0 ? mv / mt : 0.0;
}

}  // namespace sph
