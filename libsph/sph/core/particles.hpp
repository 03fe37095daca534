#pragma once
// The particle store: structure of arrays with named fields (see fields.hpp). A field exists
// only once something asks for it (`require`), so a scene without gravity never allocates
// `potential`. Vector fields are three separate component arrays (x, y, z) so that neighbour
// and gravity loops stream through memory and vectorise. Particles can be put in
// space-filling-curve order with one call that permutes every allocated field (sfc.hpp).
// A pool field (FieldKind::pool: the flaw thresholds) is one flat array of its own length;
// the particles' integer index fields (pool_index_of) point into it, so reordering,
// resizing and selecting particles move only those indices, never the pool.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/core/fields.hpp"

namespace sph {

/// Three component spans of a vector field.
struct Vec3Span {
  std::span<double> x, y, z;
  std::span<double> operator[](int c) const { return c == 0 ? x : (c == 1 ? y : z); }
};
struct ConstVec3Span {
  std::span<const double> x, y, z;
  std::span<const double> operator[](int c) const { return c == 0 ? x : (c == 1 ? y : z); }
};

class Particles {
 public:
  explicit Particles(std::size_t n = 0) : size_(n) {}

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  /// Resize every allocated field; new entries are zero.
  void resize(std::size_t n);

  bool has(Field f) const noexcept { return allocated_[index(f)]; }
  /// Allocate `f` (zero-filled) if it is not there yet. A pool is allocated empty, together
  /// with its index fields (zero: no entries), so that a pool never lacks them.
  void require(Field f);
  /// Free `f` and its memory.
  void release(Field f);
  /// The allocated fields, in enum order.
  std::vector<Field> fields() const;

  // Typed access; throws std::logic_error if the field is absent or of another kind.
  std::span<double> real(Field f);
  std::span<const double> real(Field f) const;
  Vec3Span vec(Field f);
  ConstVec3Span vec(Field f) const;
  /// Component c (0 .. component_count(kind) - 1) of a real, vector or tensor field: the
  /// generic access of the leapfrog, the checkpoints and the file writers.
  std::span<double> component(Field f, int c);
  std::span<const double> component(Field f, int c) const;
  std::span<std::int64_t> integer(Field f);
  std::span<const std::int64_t> integer(Field f) const;
  /// The values of a pool field (its own length, not size()); particle i's entries are
  /// pool(f)[first[i] .. first[i] + count[i]) with {first, count} = pool_index_of(f).
  std::span<double> pool(Field f);
  std::span<const double> pool(Field f) const;
  /// Replace the values of pool field `f` (required first if absent). The index fields are
  /// the caller's to set; nothing checks them here (io::validate_particles does).
  void assign_pool(Field f, std::vector<double> values);

  /// Reorder: afterwards particle i is the former particle order[i]. Every allocated
  /// per-particle field moves together (pools stay). `order` must be a permutation of
  /// 0..size()-1.
  void permute(std::span<const std::size_t> order);
  /// Append the particles of `other` (which must hold the same fields, or a superset is
  /// narrowed; missing fields in `other` are zero-filled). A pool of `other` is appended to
  /// this one and the appended particles' first indices are offset by this pool's former
  /// length; particles from a side without the pool get no entries (count and first 0).
  void append(const Particles& other);
  /// Keep only particles whose `keep` flag is set, in order. Pools stay whole (entries of
  /// dropped particles remain, unreferenced).
  void select(std::span<const std::uint8_t> keep);
  /// Rewrite every pool in particle order (particle i's entries follow particle i - 1's; first
  /// indices become running sums of the counts), dropping unreferenced entries: the layout a
  /// file gets, whatever order and selections the particles went through.
  void compact_pools();

  /// Bytes of field storage per particle (for benchmarks). Pools are not per particle and
  /// not included: pool_bytes() gives their total.
  std::size_t bytes_per_particle() const;
  std::size_t pool_bytes() const;

 private:
  struct Storage {
    std::array<std::vector<double>, 6> real;  // component arrays; scalars and pools use [0]
    std::vector<std::int64_t> integer;
  };
  void check(Field f, FieldKind kind) const;

  std::size_t size_ = 0;
  std::array<bool, field_count> allocated_{};
  std::array<Storage, field_count> storage_{};
};

/// sum_i m_i f_i / sum_i m_i of a real field (serial sum, in particle order: independent of the
/// thread count); 0 when the total mass is not positive.
double mass_weighted_mean(const Particles& p, Field f);

}  // namespace sph
