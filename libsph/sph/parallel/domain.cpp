#include "sph/parallel/domain.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "sph/parallel/migration.hpp"

namespace sph::parallel {

Domain::Domain(Communicator comm, DomainOptions options) : comm_(comm), options_(options) {}

void Domain::decompose(Particles& p) {
  drop_halos(p);
  box_ = global_bounding_box(std::as_const(p).vec(Field::position), comm_);
  keys_ = morton_keys(std::as_const(p).vec(Field::position), box_);
  sort_by_key_and_id(p, keys_);
  tree_ = build_key_tree(keys_, options_.bucket_size, comm_);
  std::vector<std::int64_t> cost(p.size(), 1);
  if (p.has(Field::neighbour_count)) {
    const auto n = std::as_const(p).integer(Field::neighbour_count);
    for (std::size_t i = 0; i < cost.size(); ++i) cost[i] = std::max<std::int64_t>(1, n[i]);
  }
  // Keep the boundaries while they are leaf edges of the new tree (the halo search needs
  // whole leaves) and the balance is within the policy; else split anew.
  bool keep = have_domains_ && domains_.ranks() == comm_.size();
  for (std::size_t r = 0; keep && r < domains_.bounds.size(); ++r)
    keep = std::binary_search(tree_.leaves.begin(), tree_.leaves.end(), domains_.bounds[r]);
  if (keep) keep = !options_.policy.needed(measure_balance(domains_, keys_, cost, comm_));
  if (!keep) {
    domains_ = split_by_cost(tree_, leaf_sums(tree_, keys_, cost, comm_), comm_.size(),
                             options_.policy.particle_cap);
    have_domains_ = true;
  }
  if (comm_.distributed()) migrate(p, keys_, domains_, comm_);
  owned_.assign(p.size(), 1);
  halo_count_ = 0;
  send_to_.clear();
  receive_at_.clear();
}

void Domain::exchange_halos(Particles& p, std::span<const double> support) {
  if (support.size() != p.size() || halo_count_ > 0)
    throw std::logic_error("Domain::exchange_halos: one support radius per owned particle");
  halo_support_.assign(support.begin(), support.end());
  if (!comm_.distributed()) return;
  const auto extents = near_leaf_extents(tree_, keys_, std::as_const(p).vec(Field::position),
                                         support, domains_, options_.reach, comm_, options_.period);
  HaloLists lists;
  const std::size_t own = p.size();
  parallel::exchange_halos(p, keys_, owned_, tree_, extents, domains_, options_.reach, comm_,
                           &lists, options_.period);
  halo_count_ = p.size() - own;
  send_to_ = std::move(lists.send_to);
  receive_at_ = std::move(lists.receive_at);
}

void Domain::refresh_halos(Particles& p, std::span<const Field> fields) const {
  if (!comm_.distributed()) return;
  const auto ranks = static_cast<std::size_t>(comm_.size());
  std::vector<std::vector<std::byte>> send(ranks);
  auto put = [](std::vector<std::byte>& out, const void* v, std::size_t bytes) {
    const auto* b = static_cast<const std::byte*>(v);
    out.insert(out.end(), b, b + bytes);
  };
  for (std::size_t r = 0; r < ranks; ++r)
    for (Field f : fields) {
      const FieldKind kind = info(f).kind;
      if (kind == FieldKind::integer) {
        const auto v = std::as_const(p).integer(f);
        for (std::size_t i : send_to_[r]) put(send[r], &v[i], sizeof(std::int64_t));
      } else {
        for (int c = 0; c < component_count(kind); ++c) {
          const auto v = std::as_const(p).component(f, c);
          for (std::size_t i : send_to_[r]) put(send[r], &v[i], sizeof(double));
        }
      }
    }
  const auto received = comm_.exchange(send);
  for (std::size_t r = 0; r < ranks; ++r) {
    std::size_t at = 0;
    auto get = [&](void* v, std::size_t bytes) {
      if (at + bytes > received[r].size())
        throw std::runtime_error("refresh_halos: a message ends early");
      std::memcpy(v, received[r].data() + at, bytes);
      at += bytes;
    };
    for (Field f : fields) {
      const FieldKind kind = info(f).kind;
      if (kind == FieldKind::integer) {
        auto v = p.integer(f);
        for (std::size_t i : receive_at_[r]) get(&v[i], sizeof(std::int64_t));
      } else {
        for (int c = 0; c < component_count(kind); ++c) {
          auto v = p.component(f, c);
          for (std::size_t i : receive_at_[r]) get(&v[i], sizeof(double));
        }
      }
    }
    if (at != received[r].size()) throw std::runtime_error("refresh_halos: bytes left over");
  }
}

void Domain::refresh_values(std::span<double> values, std::size_t width) const {
  if (!comm_.distributed()) return;
  const auto ranks = static_cast<std::size_t>(comm_.size());
  const std::size_t bytes = width * sizeof(double);
  std::vector<std::vector<std::byte>> send(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    send[r].resize(send_to_[r].size() * bytes);
    for (std::size_t k = 0; k < send_to_[r].size(); ++k)
      std::memcpy(send[r].data() + k * bytes, &values[send_to_[r][k] * width], bytes);
  }
  const auto received = comm_.exchange(send);
  for (std::size_t r = 0; r < ranks; ++r) {
    if (received[r].size() != receive_at_[r].size() * bytes)
      throw std::runtime_error("refresh_values: a message of the wrong length");
    for (std::size_t k = 0; k < receive_at_[r].size(); ++k)
      std::memcpy(&values[receive_at_[r][k] * width], received[r].data() + k * bytes, bytes);
  }
}

void Domain::reduce_min_to_owners(std::span<std::int8_t> values) const {
  if (!comm_.distributed()) return;
  const auto ranks = static_cast<std::size_t>(comm_.size());
  // What arrived from rank r as halos goes back to r, in the order r sent it.
  std::vector<std::vector<std::byte>> send(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    for (std::size_t i : receive_at_[r]) send[r].push_back(static_cast<std::byte>(values[i]));
  const auto received = comm_.exchange(send);
  for (std::size_t r = 0; r < ranks; ++r) {
    if (received[r].size() != send_to_[r].size())
      throw std::runtime_error("reduce_min_to_owners: a message of the wrong length");
    for (std::size_t k = 0; k < send_to_[r].size(); ++k) {
      const auto v = static_cast<std::int8_t>(received[r][k]);
      std::int8_t& mine = values[send_to_[r][k]];
      mine = std::min(mine, v);
    }
  }
}

void Domain::drop_halos(Particles& p) {
  if (halo_count_ == 0) return;
  p.select(owned_);
  p.compact_pools();  // the halos' flaws go with them (select keeps a pool whole)
  std::vector<std::uint64_t> kept;
  kept.reserve(p.size());
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (owned_[i]) kept.push_back(keys_[i]);
  keys_ = std::move(kept);
  owned_.assign(p.size(), 1);
  halo_count_ = 0;
  send_to_.clear();
  receive_at_.clear();
}

}  // namespace sph::parallel
