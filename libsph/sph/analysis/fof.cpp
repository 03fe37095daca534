#include "sph/analysis/fof.hpp"

#include <atomic>
#include <cmath>
#include <numeric>
#include <string>

#include "sph/core/error.hpp"
#include "sph/core/sfc.hpp"
#include "sph/tree/neighbour_search.hpp"

namespace sph::analysis {

namespace {

/// Lock-free disjoint sets: a root only ever points to a smaller index, so no cycle can form
/// whatever the interleaving (Anderson & Woll 1991, "Wait-free parallel algorithms for the
/// union-find problem"); finds halve paths with a benign compare-and-swap.
class ConcurrentUnionFind {
 public:
  explicit ConcurrentUnionFind(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i].store(static_cast<std::uint32_t>(i));
  }
  std::uint32_t find(std::uint32_t x) {
    for (;;) {
      std::uint32_t p = parent_[x].load(std::memory_order_relaxed);
      if (p == x) return x;
      std::uint32_t g = parent_[p].load(std::memory_order_relaxed);
      if (g != p) parent_[x].compare_exchange_weak(p, g, std::memory_order_relaxed);
      x = g;
    }
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    for (;;) {
      a = find(a);
      b = find(b);
      if (a == b) return;
      if (a < b) std::swap(a, b);  // link the larger root under the smaller
      std::uint32_t expected = a;
      if (parent_[a].compare_exchange_strong(expected, b, std::memory_order_acq_rel)) return;
    }
  }

 private:
  std::vector<std::atomic<std::uint32_t>> parent_;
};

void check_rule(const LinkRule& rule, std::size_t n, std::span<const double> h) {
  if (rule.absolute) {
    if (!(*rule.absolute > 0) || !std::isfinite(*rule.absolute))
      throw InputError("--absolute-link", "linking length must be positive and finite, got " +
                                              std::to_string(*rule.absolute));
  } else {
    if (!(rule.b > 0) || !std::isfinite(rule.b))
      throw InputError("--link", "linking factor must be positive and finite, got " +
                                     std::to_string(rule.b));
    if (h.size() != n)
      throw InputError("SmoothingLengths", "needed for a linking length relative to h");
  }
}

/// Labels = smallest index of each set (the roots already are, since unions keep the smaller).
template <class UF>
std::vector<std::uint32_t> labels_of(UF& uf, std::size_t n) {
  std::vector<std::uint32_t> label(n);
  for (std::size_t i = 0; i < n; ++i) label[i] = uf.find(static_cast<std::uint32_t>(i));
  return label;
}

}  // namespace

std::vector<std::uint32_t> friends_of_friends(ConstVec3Span position, std::span<const double> h,
                                              const LinkRule& rule) {
  const std::size_t n = position.x.size();
  check_rule(rule, n, h);
  if (n == 0) return {};

  // The tree expects Morton order: walk a sorted copy, then map labels back.
  const std::vector<std::size_t> order = morton_order(position);
  std::vector<double> xs(n), ys(n), zs(n), hs(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    xs[k] = position.x[i];
    ys[k] = position.y[i];
    zs[k] = position.z[i];
    hs[k] = rule.absolute ? *rule.absolute : h[i];
  }
  const ConstVec3Span sorted{xs, ys, zs};
  // Support H = b h (or L): the symmetric walk's candidates then include every linked pair.
  const double factor = rule.absolute ? 1.0 : rule.b;
  tree::NeighbourSearch search;
  search.build(sorted, hs, factor);

  ConcurrentUnionFind uf(n);
  search.for_each_group(tree::NeighbourMode::symmetric,
                        [&](std::uint32_t first, std::uint32_t last,
                            std::span<const std::uint32_t> candidates) {
                          for (std::uint32_t i = first; i < last; ++i) {
                            const double xi = xs[i], yi = ys[i], zi = zs[i], hi = hs[i];
                            for (std::uint32_t j : candidates) {
                              if (j <= i && j >= first) continue;  // pair seen from i' < j
                              const double link = fof_link_length(rule, hi, hs[j]);
                              if (fof_linked(xs[j] - xi, ys[j] - yi, zs[j] - zi, link))
                                uf.unite(i, j);
                            }
                          }
                        });

  // Back to input order; label = smallest input index of the group.
  std::vector<std::uint32_t> root_min(n, UINT32_MAX);
  std::vector<std::uint32_t> root(n);
  for (std::size_t k = 0; k < n; ++k) {
    root[k] = uf.find(static_cast<std::uint32_t>(k));
    const auto i = static_cast<std::uint32_t>(order[k]);
    if (i < root_min[root[k]]) root_min[root[k]] = i;
  }
  std::vector<std::uint32_t> label(n);
  for (std::size_t k = 0; k < n; ++k) label[order[k]] = root_min[root[k]];
  return label;
}

std::vector<std::uint32_t> friends_of_friends_brute_force(ConstVec3Span position,
                                                          std::span<const double> h,
                                                          const LinkRule& rule) {
  const std::size_t n = position.x.size();
  check_rule(rule, n, h);
  ConcurrentUnionFind uf(n);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double link = fof_link_length(rule, rule.absolute ? 0.0 : h[i],
                                          rule.absolute ? 0.0 : h[j]);
      if (fof_linked(position.x[j] - position.x[i], position.y[j] - position.y[i],
                     position.z[j] - position.z[i], link))
        uf.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  return labels_of(uf, n);
}

}  // namespace sph::analysis
