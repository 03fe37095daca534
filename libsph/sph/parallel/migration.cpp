#include "sph/parallel/migration.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace sph::parallel {
namespace {
constexpr std::uint64_t pack_magic = 0x5350485041434b31ULL;  // "SPHPACK1"

static_assert(field_count <= 64, "the field mask of a packed message is one 64-bit word");

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* b = reinterpret_cast<const std::byte*>(&v);
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
  std::vector<std::byte> bytes;
};

class Reader {
 public:
  explicit Reader(std::span<const std::byte> b) : bytes_(b) {}
  template <class T>
  T get() {
    if (at_ + sizeof(T) > bytes_.size())
      throw std::runtime_error("unpack: message ends early (" + std::to_string(bytes_.size()) +
                               " bytes)");
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
};
}  // namespace

std::vector<std::byte> pack(const Particles& p, std::span<const std::size_t> which) {
  Writer w;
  std::uint64_t mask = 0;
  for (Field f : p.fields()) mask |= std::uint64_t{1} << index(f);
  w.put(pack_magic);
  w.put(static_cast<std::uint64_t>(which.size()));
  w.put(mask);
  for (Field f : p.fields()) {
    const FieldKind kind = info(f).kind;
    if (kind == FieldKind::pool) {
      const PoolIndex ix = pool_index_of(f);
      const auto first = p.integer(ix.first), count = p.integer(ix.count);
      const auto values = p.pool(f);
      std::uint64_t entries = 0;
      for (std::size_t i : which) entries += static_cast<std::uint64_t>(count[i]);
      w.put(entries);
      for (std::size_t i : which)
        for (std::int64_t k = 0; k < count[i]; ++k)
          w.put(values[static_cast<std::size_t>(first[i] + k)]);
    } else if (kind == FieldKind::integer) {
      const auto v = p.integer(f);
      for (std::size_t i : which) w.put(v[i]);
    } else {
      for (int c = 0; c < component_count(kind); ++c) {
        const auto v = p.component(f, c);
        for (std::size_t i : which) w.put(v[i]);
      }
    }
  }
  return std::move(w.bytes);
}

void unpack_append(Particles& p, std::span<const std::byte> bytes) {
  if (bytes.empty()) return;
  Reader r(bytes);
  if (r.get<std::uint64_t>() != pack_magic)
    throw std::runtime_error("unpack: not a packed particle message");
  const auto n = static_cast<std::size_t>(r.get<std::uint64_t>());
  const auto mask = r.get<std::uint64_t>();
  std::uint64_t mine = 0;
  for (Field f : p.fields()) mine |= std::uint64_t{1} << index(f);
  if (mask != mine && mine != 0)
    throw std::runtime_error("unpack: the sender's particles carry other fields");
  Particles in(n);
  for (std::size_t f = 0; f < field_count; ++f)
    if (mask >> f & 1) in.require(static_cast<Field>(f));
  for (Field f : in.fields()) {
    const FieldKind kind = info(f).kind;
    if (kind == FieldKind::pool) {
      const auto entries = static_cast<std::size_t>(r.get<std::uint64_t>());
      std::vector<double> values(entries);
      for (auto& v : values) v = r.get<double>();
      in.assign_pool(f, std::move(values));
    } else if (kind == FieldKind::integer) {
      for (auto& v : in.integer(f)) v = r.get<std::int64_t>();
    } else {
      for (int c = 0; c < component_count(kind); ++c)
        for (auto& v : in.component(f, c)) v = r.get<double>();
    }
  }
  if (!r.done()) throw std::runtime_error("unpack: bytes left after the last field");
  // The pools were compacted in particle order: first indices are running sums of counts.
  for (Field f : in.fields()) {
    if (info(f).kind != FieldKind::pool) continue;
    const PoolIndex ix = pool_index_of(f);
    auto first = in.integer(ix.first);
    const auto count = in.integer(ix.count);
    std::int64_t at = 0;
    for (std::size_t i = 0; i < n; ++i) {
      first[i] = at;
      at += count[i];
    }
    if (static_cast<std::size_t>(at) != in.pool(f).size())
      throw std::runtime_error("unpack: pool entries do not match the particles' counts");
  }
  p.append(in);
}

BoundingBox global_bounding_box(ConstVec3Span position, const Communicator& comm) {
  BoundingBox b = bounding_box(position);
  if (position.x.empty())
    for (int c = 0; c < 3; ++c) {
      b.lo[c] = std::numeric_limits<double>::infinity();
      b.hi[c] = -std::numeric_limits<double>::infinity();
    }
  comm.min(b.lo);
  comm.max(b.hi);
  if (!(b.lo[0] <= b.hi[0])) b = BoundingBox{};  // no particle anywhere
  return b;
}

std::vector<std::size_t> key_and_id_order(std::span<const std::uint64_t> keys,
                                          std::span<const std::int64_t> id) {
  if (keys.size() != id.size()) throw std::invalid_argument("key_and_id_order: one key each");
  std::vector<std::size_t> order(keys.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto before = [&](std::size_t a, std::size_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : id[a] < id[b];
  };
  // Step after step the particles are nearly in order already (stable_sort is at its best
  // there, sfc.cpp says why), often wholly.
  if (std::is_sorted(order.begin(), order.end(), before)) return order;
  std::stable_sort(order.begin(), order.end(), before);
  return order;
}

void sort_by_key_and_id(Particles& p, std::vector<std::uint64_t>& keys) {
  if (keys.size() != p.size()) throw std::invalid_argument("sort_by_key_and_id: one key each");
  const auto order = key_and_id_order(keys, std::as_const(p).integer(Field::particle_id));
  p.permute(order);
  std::vector<std::uint64_t> sorted(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = keys[order[i]];
  keys = std::move(sorted);
}

std::vector<std::size_t> deliver(const Particles& source, std::span<const std::uint64_t> keys,
                                 const std::vector<std::vector<std::size_t>>& to_rank,
                                 Particles& into, std::vector<std::uint64_t>& into_keys,
                                 const Communicator& comm) {
  const auto ranks = static_cast<std::size_t>(comm.size());
  if (to_rank.size() != ranks || keys.size() != source.size())
    throw std::invalid_argument("deliver: one list per rank and one key per particle expected");
  std::vector<std::vector<std::byte>> send(ranks), send_keys(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    send[r] = pack(source, to_rank[r]);
    send_keys[r].resize(to_rank[r].size() * sizeof(std::uint64_t));
    for (std::size_t k = 0; k < to_rank[r].size(); ++k)
      std::memcpy(send_keys[r].data() + k * sizeof(std::uint64_t), &keys[to_rank[r][k]],
                  sizeof(std::uint64_t));
  }
  // Everything is packed before `into` grows: `into` may be `source`.
  const auto received = comm.exchange(send);
  const auto received_keys = comm.exchange(send_keys);
  std::vector<std::size_t> counts(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    unpack_append(into, received[r]);
    const std::size_t n = received_keys[r].size() / sizeof(std::uint64_t);
    counts[r] = n;
    const std::size_t at = into_keys.size();
    into_keys.resize(at + n);
    std::memcpy(into_keys.data() + at, received_keys[r].data(), n * sizeof(std::uint64_t));
  }
  if (into_keys.size() != into.size())
    throw std::runtime_error("deliver: the keys and the particles received differ in number");
  return counts;
}

Particles gather_to_root(const Particles& p, const Communicator& comm) {
  std::vector<std::size_t> all(p.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  std::vector<std::vector<std::byte>> send(static_cast<std::size_t>(comm.size()));
  send[0] = pack(p, all);
  const auto received = comm.exchange(send);
  Particles gathered(0);
  for (Field f : p.fields()) gathered.require(f);
  if (comm.root())
    for (const auto& message : received) unpack_append(gathered, message);
  return gathered;
}

void migrate(Particles& p, std::vector<std::uint64_t>& keys, const Domains& domains,
             const Communicator& comm) {
  if (keys.size() != p.size()) throw std::invalid_argument("migrate: one key per particle");
  if (domains.ranks() != comm.size())
    throw std::invalid_argument("migrate: the domains are for " + std::to_string(domains.ranks()) +
                                " ranks, the run has " + std::to_string(comm.size()));
  const auto ranks = static_cast<std::size_t>(comm.size());
  const auto me = static_cast<std::size_t>(comm.rank());
  // Those that stay are not packed (most of them, step after step): kept in place, the
  // arrivals appended, then one sort.
  std::vector<std::vector<std::size_t>> leaving(ranks);
  std::vector<std::uint8_t> stay(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto owner = static_cast<std::size_t>(domains.owner(keys[i]));
    stay[i] = owner == me ? 1 : 0;
    if (owner != me) leaving[owner].push_back(i);
  }
  Particles arrived(0);
  for (Field f : p.fields()) arrived.require(f);
  std::vector<std::uint64_t> arrived_keys;
  deliver(p, keys, leaving, arrived, arrived_keys, comm);
  p.select(stay);
  p.compact_pools();  // the leaving particles' flaws go with them
  std::vector<std::uint64_t> kept;
  kept.reserve(p.size() + arrived_keys.size());
  for (std::size_t i = 0; i < stay.size(); ++i)
    if (stay[i]) kept.push_back(keys[i]);
  if (arrived.size() > 0) p.append(arrived);
  kept.insert(kept.end(), arrived_keys.begin(), arrived_keys.end());
  keys = std::move(kept);
  sort_by_key_and_id(p, keys);
}

}  // namespace sph::parallel
