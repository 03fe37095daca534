// Friends-of-friends (sph/analysis/fof.hpp) against its O(N^2) twin, edge cases of the linking
// rule |r_ij| < b (h_i + h_j)/2, and independence of particle order. The partitions must match
// exactly: both versions apply the same inline pair test, so there is no tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include "sph/analysis/clumps.hpp"
#include "sph/analysis/fof.hpp"
#include "sph/core/error.hpp"

namespace {

using namespace sph;
using analysis::LinkRule;

struct Cloud {
  std::vector<double> x, y, z, h;
  ConstVec3Span pos() const { return {x, y, z}; }
  void add(double a, double b, double c, double hh) {
    x.push_back(a);
    y.push_back(b);
    z.push_back(c);
    h.push_back(hh);
  }
};

Cloud random_cloud(std::size_t n, std::uint64_t seed) {
  Cloud c;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i) c.add(u(rng), u(rng), u(rng), 0.02 + 0.06 * u(rng));
  return c;
}

/// Gaussian blobs of different sizes plus a sparse background with large h (like debris).
Cloud clustered_cloud(std::size_t n, std::uint64_t seed) {
  Cloud c;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  const int blobs = 8;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 10 == 0) {
      c.add(10 * u(rng), 10 * u(rng), 10 * u(rng), 0.3 + 0.5 * u(rng));
      continue;
    }
    const int b = static_cast<int>(i % blobs);
    const double s = 0.05 * (1 + b);
    c.add(b * 1.2 + s * g(rng), 5 + s * g(rng), 5 + s * g(rng),
          0.02 * (1 + b) * (1 + 0.2 * u(rng)));
  }
  return c;
}

std::size_t groups(const std::vector<std::uint32_t>& label) {
  std::vector<std::uint32_t> l = label;
  std::sort(l.begin(), l.end());
  return static_cast<std::size_t>(std::unique(l.begin(), l.end()) - l.begin());
}

TEST(AnalysisFof, MatchesBruteForceOnRandomSets) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Cloud c = random_cloud(3000, seed);
    for (double b : {0.3, 0.6, 1.0}) {
      LinkRule rule;
      rule.b = b;
      const auto tree = analysis::friends_of_friends(c.pos(), c.h, rule);
      const auto brute = analysis::friends_of_friends_brute_force(c.pos(), c.h, rule);
      EXPECT_EQ(tree, brute) << "seed " << seed << " b " << b;  // same labels: smallest index
      EXPECT_GT(groups(tree), 1u);
    }
    LinkRule abs;
    abs.absolute = 0.03;
    EXPECT_EQ(analysis::friends_of_friends(c.pos(), {}, abs),
              analysis::friends_of_friends_brute_force(c.pos(), {}, abs));
  }
}

TEST(AnalysisFof, MatchesBruteForceOnClusteredSets) {
  for (std::uint64_t seed : {7u, 8u}) {
    const Cloud c = clustered_cloud(4000, seed);
    LinkRule rule;
    const auto tree = analysis::friends_of_friends(c.pos(), c.h, rule);
    EXPECT_EQ(tree, analysis::friends_of_friends_brute_force(c.pos(), c.h, rule));
    EXPECT_GE(groups(tree), 8u);
  }
}

TEST(AnalysisFof, PairExactlyAtTheLinkingLengthIsNotLinked) {
  // Coordinates and lengths exact in binary: r = 1 exactly.
  Cloud c;
  c.add(0, 0, 0, 1.0);
  c.add(1, 0, 0, 1.0);  // r = 1 = 1.0 * (1 + 1)/2: not linked (strict)
  c.add(0, 3, 0, 0.5);
  c.add(0, 3.75, 0, 1.0);  // r = 0.75 = (0.5 + 1)/2: not linked
  c.add(0, 6, 0, 0.5);
  c.add(0, 6.5, 0, 0.5 + 0x1p-20);  // just inside: linked
  LinkRule rule;
  auto l = analysis::friends_of_friends(c.pos(), c.h, rule);
  EXPECT_NE(l[0], l[1]);
  EXPECT_NE(l[2], l[3]);
  EXPECT_EQ(l[4], l[5]);
  EXPECT_EQ(l, analysis::friends_of_friends_brute_force(c.pos(), c.h, rule));
  rule.b = 2.0;  // now r = 1 < 2: linked; rule scales with b
  l = analysis::friends_of_friends(c.pos(), c.h, rule);
  EXPECT_EQ(l[0], l[1]);
  EXPECT_EQ(l[2], l[3]);
  LinkRule abs;
  abs.absolute = 1.0;  // absolute: exactly 1 apart is not linked, 0.75 is
  l = analysis::friends_of_friends(c.pos(), c.h, abs);
  EXPECT_NE(l[0], l[1]);
  EXPECT_EQ(l[2], l[3]);
}

TEST(AnalysisFof, ChainLinksTransitively) {
  Cloud c;
  for (int i = 0; i < 50; ++i) c.add(0.9 * i, 0, 0, 1.0);  // each 0.9 from the next
  c.add(100, 0, 0, 1.0);
  const auto l = analysis::friends_of_friends(c.pos(), c.h, LinkRule{});
  for (int i = 0; i < 50; ++i) EXPECT_EQ(l[static_cast<std::size_t>(i)], 0u);
  EXPECT_EQ(l[50], 50u);
}

TEST(AnalysisFof, BadLinkingLengthIsAnInputError) {
  const Cloud c = random_cloud(10, 1);
  LinkRule rule;
  rule.b = 0;
  EXPECT_THROW(analysis::friends_of_friends(c.pos(), c.h, rule), InputError);
  rule.b = 1;
  EXPECT_THROW(analysis::friends_of_friends(c.pos(), {}, rule), InputError);
  LinkRule abs;
  abs.absolute = -1;
  EXPECT_THROW(analysis::friends_of_friends(c.pos(), {}, abs), InputError);
  EXPECT_TRUE(analysis::friends_of_friends(ConstVec3Span{}, {}, LinkRule{}).empty());
}

Particles to_particles(const Cloud& c) {
  Particles p(c.x.size());
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::particle_id, Field::material_id})
    p.require(f);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    p.vec(Field::position).x[i] = c.x[i];
    p.vec(Field::position).y[i] = c.y[i];
    p.vec(Field::position).z[i] = c.z[i];
    p.vec(Field::velocity).x[i] = c.x[i];
    p.real(Field::smoothing_length)[i] = c.h[i];
    p.real(Field::mass)[i] = 1.0 + static_cast<double>(i % 3);
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
    p.integer(Field::material_id)[i] = (i % 4 == 0) ? 100 : 101;
  }
  return p;
}

TEST(AnalysisFof, CatalogueDoesNotDependOnParticleOrder) {
  const Cloud c = clustered_cloud(5000, 11);
  Particles p = to_particles(c);
  const auto a = analysis::find_clumps(p, LinkRule{});
  std::vector<std::size_t> perm(p.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(5));
  Particles q = p;
  q.permute(perm);
  const auto b = analysis::find_clumps(q, LinkRule{});
  ASSERT_EQ(a.table.groups.size(), b.table.groups.size());
  // Masses are sums in another order: equal to rounding (1e-12 relative, ~N eps).
  for (std::size_t k = 0; k < a.table.groups.size(); ++k) {
    const auto &ga = a.table.groups[k], &gb = b.table.groups[k];
    EXPECT_EQ(ga.n_particles, gb.n_particles);
    EXPECT_NEAR(ga.mass, gb.mass, 1e-12 * ga.mass);
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(ga.com[static_cast<std::size_t>(d)], gb.com[static_cast<std::size_t>(d)], 1e-9);
  }
  for (std::size_t k = 0; k < q.size(); ++k) EXPECT_EQ(b.clump_id[k], a.clump_id[perm[k]]);
  // Bookkeeping: listed clumps plus unbound mass is the total.
  double listed = 0;
  for (const auto& g : a.table.groups) listed += g.mass;
  EXPECT_NEAR(listed + a.table.unbound_mass, a.table.total_mass, 1e-12 * a.table.total_mass);
  EXPECT_GE(a.table.groups.front().mass, a.table.groups.back().mass);
  double mat = 0;
  for (const auto& [id, mm] : a.table.groups.front().material_mass) mat += mm;
  EXPECT_NEAR(mat, a.table.groups.front().mass, 1e-12 * mat);
}

TEST(AnalysisFof, UnlinkableParticlesSplitAChainIntoFragments) {
  // A chain of 30 particles 0.9 apart (one clump) with particles 10 and 20 not linkable (fully
  // damaged, `analyze clumps --max-damage`): three fragments of 10, 9 and 9, the two broken
  // particles alone, the catalogue's masses still summing to the total.
  Cloud c;
  for (int i = 0; i < 30; ++i) c.add(0.9 * i, 0, 0, 1.0);
  Particles p = to_particles(c);
  std::vector<std::uint8_t> linkable(30, 1);
  linkable[10] = linkable[20] = 0;
  const auto cat = analysis::find_clumps(p, LinkRule{}, 2, linkable);
  ASSERT_EQ(cat.table.groups.size(), 3u);
  std::vector<std::size_t> sizes;
  for (const auto& g : cat.table.groups) sizes.push_back(g.n_particles);
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{9, 9, 10}));
  EXPECT_EQ(cat.clump_id[10], 0);
  EXPECT_EQ(cat.clump_id[20], 0);
  EXPECT_NE(cat.clump_id[9], cat.clump_id[11]);
  double listed = 0;
  for (const auto& g : cat.table.groups) listed += g.mass;
  EXPECT_DOUBLE_EQ(listed + cat.table.unbound_mass, cat.table.total_mass);
  // All linkable: the whole chain, as without a mask.
  const auto whole = analysis::find_clumps(p, LinkRule{}, 2, std::vector<std::uint8_t>(30, 1));
  ASSERT_EQ(whole.table.groups.size(), 1u);
  EXPECT_EQ(whole.clump_id, analysis::find_clumps(p, LinkRule{}).clump_id);
}

}  // namespace
