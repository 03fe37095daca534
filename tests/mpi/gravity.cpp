// Self-gravity over ranks (sph/parallel/distributed_gravity.hpp) against the serial tree code
// on 1-4 ranks: every particle's acceleration and potential bit for bit, the potential energy
// and the interaction counts equal, for kernel softening with the grad-h terms and the
// relative criterion, for a subset of active sinks, for fixed softening and for the cubic
// spline with mean pair softening; sink groups that straddle the domains' boundaries and
// groups split for their mixed supports (one particle in eleven has a 2.5x wider h) occur on
// every rank count. A mutation check: the serial result of a different opening angle is not
// matched (the comparison can fail).
#include "sph/gravity/gravity.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "sph/core/sfc.hpp"
#include "sph/gravity/tree_walk.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/parallel/decomposition_report.hpp"
#include "sph/parallel/distributed_gravity.hpp"
#include "sph/parallel/essential_size.hpp"
#include "sph/parallel/migration.hpp"
#include "support/mpi_decomposed.hpp"
#include "support/particle_cloud.hpp"

namespace {
using namespace sph;
using namespace sph::parallel;

Communicator world() {
  return Communicator::world();
}

// The cloud with supports of mixed widths, densities and Omega for the grad-h terms, and last
// step's accelerations for the relative criterion.
Particles gravity_cloud(std::size_t n, unsigned seed = 7) {
  Particles p = test::particle_cloud(n, seed);
  for (Field f : {Field::density, Field::grad_h, Field::acceleration}) p.require(f);
  auto h = p.real(Field::smoothing_length);
  auto rho = p.real(Field::density);
  auto omega = p.real(Field::grad_h);
  auto a = p.vec(Field::acceleration);
  const auto x = std::as_const(p).vec(Field::position);
  const auto m = std::as_const(p).real(Field::mass);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 11 == 0) h[i] *= 2.5;
    rho[i] = 60.0 * m[i] / (h[i] * h[i] * h[i]);
    omega[i] = 1.0 + 0.01 * static_cast<double>(i % 13);
    a.x[i] = -x.x[i] - 0.1;
    a.y[i] = -x.y[i] + 0.03 * static_cast<double>(i % 5);
    a.z[i] = -x.z[i];
  }
  return p;
}

struct Case {
  std::string name;
  gravity::GravityConfig config;
  bool grad_h = false;
  bool relative = false;
  std::size_t active_every = 0;  // 0: all sinks active
};

struct Outcome {
  explicit Outcome(std::size_t n) : ax(n), ay(n), az(n), phi(n) {}
  std::vector<double> ax, ay, az, phi;
  gravity::GravityResult result;
};

gravity::GradHTerms grad_h_terms(const Particles& p, bool on) {
  gravity::GradHTerms g;
  if (!on) return g;
  g.omega = p.real(Field::grad_h);
  g.density = p.real(Field::density);
  return g;
}

std::vector<std::uint8_t> active_mask(const Particles& p, std::size_t every) {
  if (every == 0) return {};
  const auto id = p.integer(Field::particle_id);
  std::vector<std::uint8_t> mask(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    mask[i] = static_cast<std::size_t>(id[i]) % every == 0 ? 1 : 0;
  return mask;
}

// The serial run's call: the particles in (key, ID) order, the step's tree over them.
Outcome serial(const Particles& all, const BoundingBox& box, const Case& c) {
  Particles ref = all;
  std::vector<std::uint64_t> keys = morton_keys(std::as_const(ref).vec(Field::position), box);
  sort_by_key_and_id(ref, keys);
  tree::Octree t;
  t.build(std::as_const(ref).vec(Field::position), keys, {}, 1.0, c.config.leaf_size);
  const std::size_t n = ref.size();
  Outcome o(n);
  const std::vector<std::uint8_t> active = active_mask(ref, c.active_every);
  o.result = gravity::compute_gravity(
      std::as_const(ref).vec(Field::position), std::as_const(ref).real(Field::mass),
      std::as_const(ref).real(Field::smoothing_length), c.config, Vec3Span{o.ax, o.ay, o.az}, o.phi,
      c.relative ? std::as_const(ref).vec(Field::acceleration) : ConstVec3Span{},
      grad_h_terms(ref, c.grad_h), &t, active);
  return o;
}

// The same over the ranks: this rank's share after the decomposition.
Outcome distributed(const test::Decomposed& d, const Case& c) {
  const Particles& p = d.particles;
  const std::size_t n = p.size();
  Outcome o(n);
  const std::vector<std::uint8_t> active = active_mask(p, c.active_every);
  o.result =
      distributed_gravity(d.keys, p.vec(Field::position), p.real(Field::mass),
                          p.real(Field::smoothing_length), c.config, Vec3Span{o.ax, o.ay, o.az},
                          o.phi, c.relative ? p.vec(Field::acceleration) : ConstVec3Span{},
                          grad_h_terms(p, c.grad_h), active, world());
  return o;
}

// Particles of this rank whose results differ from the serial ones (bits).
std::size_t differing(const Outcome& got, const Outcome& want, std::size_t first) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < got.ax.size(); ++i) {
    const std::size_t g = first + i;
    bad += std::memcmp(&got.ax[i], &want.ax[g], sizeof(double)) != 0 ||
           std::memcmp(&got.ay[i], &want.ay[g], sizeof(double)) != 0 ||
           std::memcmp(&got.az[i], &want.az[g], sizeof(double)) != 0 ||
           std::memcmp(&got.phi[i], &want.phi[g], sizeof(double)) != 0;
  }
  return bad;
}

std::size_t first_global(std::size_t n) {
  const auto counts = world().gather_all(std::vector<std::int64_t>{static_cast<std::int64_t>(n)});
  std::size_t first = 0;
  for (int r = 0; r < world().rank(); ++r) first += static_cast<std::size_t>(counts[r]);
  return first;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  gravity::GravityConfig kernel;  // tree, Wendland C2 kernel softening, average pairs
  kernel.relative_alpha = 0.002;
  out.push_back({"kernel softening, grad-h terms, relative criterion", kernel, true, true, 0});
  out.push_back({"active subset", kernel, true, true, 3});
  gravity::GravityConfig fixed;
  fixed.softening = gravity::SofteningKind::fixed;
  fixed.epsilon = 0.02;
  fixed.theta = 0.7;
  out.push_back({"fixed softening", fixed, false, false, 0});
  gravity::GravityConfig cubic;
  cubic.softening = gravity::SofteningKind::cubic_spline;
  cubic.pair = gravity::PairSoftening::mean;
  cubic.theta = 0.4;
  out.push_back({"cubic spline, mean pairs", cubic, false, false, 0});
  return out;
}

// Sink groups of the serial tree that straddle this rank's first boundary (a group is whole
// subtrees or merged siblings, and siblings can lie in two domains).
std::int64_t straddling_groups(const Particles& all, const BoundingBox& box,
                               const test::Decomposed& d, const gravity::GravityConfig& config) {
  Particles ref = all;
  std::vector<std::uint64_t> keys = morton_keys(std::as_const(ref).vec(Field::position), box);
  sort_by_key_and_id(ref, keys);
  const gravity::TreeWalk walk(
      std::as_const(ref).vec(Field::position), std::as_const(ref).real(Field::mass),
      std::as_const(ref).real(Field::smoothing_length), config, {}, grad_h_terms(ref, true));
  tree::Octree t;
  t.build(std::as_const(ref).vec(Field::position), keys, walk.reach(), 1.0, config.leaf_size);
  const auto boundary = static_cast<std::uint32_t>(first_global(d.particles.size()));
  std::int64_t straddling = 0;
  for (const tree::Node& g : walk.split_groups(tree::group_nodes(t, config.group_size)))
    straddling += g.first < boundary && g.last > boundary;
  return world().sum(straddling);
}

// A cloud whose decomposition on this rank count puts a domain boundary inside a sink group
// (the first of a few seeds that does; every rank count from 2 to 4 has one).
struct HardCloud {
  Particles all;
  BoundingBox box;
  test::Decomposed d;
};
HardCloud hard_cloud(std::size_t n) {
  for (unsigned seed = 7;; ++seed) {
    Particles all = gravity_cloud(n, seed);
    const BoundingBox box = bounding_box(std::as_const(all).vec(Field::position));
    test::Decomposed d = test::decomposed_share(all, box, 64, world());
    if (world().size() == 1 || straddling_groups(all, box, d, cases()[0].config) > 0 ||
        seed == 40) {
      if (world().root()) std::printf("seed %u\n", seed);
      return {std::move(all), box, std::move(d)};
    }
  }
}

TEST(DistributedGravity, EqualsTheSerialTreeCodeBitForBit) {
  const HardCloud hard = hard_cloud(12000);
  const Particles& all = hard.all;
  const BoundingBox& box = hard.box;
  const test::Decomposed& d = hard.d;
  const std::size_t first = first_global(d.particles.size());
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Outcome want = serial(all, box, c);
    const Outcome got = distributed(d, c);
    const std::size_t bad = differing(got, want, first);
    EXPECT_EQ(world().sum(static_cast<std::int64_t>(bad)), 0);
    EXPECT_EQ(
        std::memcmp(&got.result.potential_energy, &want.result.potential_energy, sizeof(double)), 0)
        << got.result.potential_energy << " vs " << want.result.potential_energy;
    EXPECT_EQ(got.result.particle_interactions, want.result.particle_interactions);
    EXPECT_EQ(got.result.near_interactions, want.result.near_interactions);
    EXPECT_EQ(got.result.softened_interactions, want.result.softened_interactions);
    EXPECT_EQ(got.result.multipole_interactions, want.result.multipole_interactions);
  }
}

// Direct summation over ranks: every rank sums its sinks over every source in the global
// order, with the grad-h terms and an active subset, as the serial call does.
TEST(DistributedGravity, DirectSummationEqualsTheSerialOneBitForBit) {
  const Particles all = gravity_cloud(1500, 11);
  const BoundingBox box = bounding_box(std::as_const(all).vec(Field::position));
  const test::Decomposed d = test::decomposed_share(all, box, 64, world());
  const std::size_t first = first_global(d.particles.size());
  gravity::GravityConfig kernel;
  kernel.mode = gravity::GravityMode::direct;
  gravity::GravityConfig fixed = kernel;
  fixed.softening = gravity::SofteningKind::fixed;
  fixed.epsilon = 0.02;
  for (const Case& c :
       {Case{"direct, kernel softening, grad-h terms, active subset", kernel, true, false, 3},
        Case{"direct, fixed softening", fixed, false, false, 0}}) {
    SCOPED_TRACE(c.name);
    const Outcome want = serial(all, box, c);
    const Outcome got = distributed(d, c);
    EXPECT_EQ(world().sum(static_cast<std::int64_t>(differing(got, want, first))), 0);
    EXPECT_EQ(
        std::memcmp(&got.result.potential_energy, &want.result.potential_energy, sizeof(double)), 0)
        << got.result.potential_energy << " vs " << want.result.potential_energy;
    EXPECT_EQ(got.result.particle_interactions, want.result.particle_interactions);
  }
}

TEST(DistributedGravity, TheCloudHasStraddlingAndSplitGroups) {
  const HardCloud c = hard_cloud(12000);
  if (world().size() > 1) {
    EXPECT_GE(straddling_groups(c.all, c.box, c.d, cases()[0].config), 1);
  }
  // Split groups (the wide particles among compact ones).
  Particles ref = c.all;
  std::vector<std::uint64_t> keys = morton_keys(std::as_const(ref).vec(Field::position), c.box);
  sort_by_key_and_id(ref, keys);
  const gravity::GravityConfig config = cases()[0].config;
  const gravity::TreeWalk walk(
      std::as_const(ref).vec(Field::position), std::as_const(ref).real(Field::mass),
      std::as_const(ref).real(Field::smoothing_length), config, {}, grad_h_terms(ref, true));
  tree::Octree t;
  t.build(std::as_const(ref).vec(Field::position), keys, walk.reach(), 1.0, config.leaf_size);
  const std::vector<tree::Node> groups = tree::group_nodes(t, config.group_size);
  EXPECT_GT(walk.split_groups(groups).size(), groups.size() + 50);
}

TEST(DistributedGravity, TheComparisonSeesAnotherOpeningAngle) {
  const Particles all = gravity_cloud(4000);
  const BoundingBox box = bounding_box(all.vec(Field::position));
  const test::Decomposed d = test::decomposed_share(all, box, 64, world());
  Case c = cases()[0];
  const Outcome got = distributed(d, c);
  c.config.theta = 0.45;
  const Outcome want = serial(all, box, c);
  EXPECT_GT(world().sum(
                static_cast<std::int64_t>(differing(got, want, first_global(d.particles.size())))),
            100);
}

// Memory per rank scales with its share (issue 22): a rank holds the top of the tree, its
// own subtrees and particles, and of the other ranks' exactly the nodes its walks test and
// the particles they read: counted here on the serial tree by walking this rank's sink groups
// (gravity::probe_walks with one probe per group: the walks' own decisions).
TEST(DistributedGravity, EachRankHoldsWhatItsWalksReadAndNothingElse) {
  const Particles all = gravity_cloud(48000, 3);
  const BoundingBox box = bounding_box(all.vec(Field::position));
  const test::Decomposed d = test::decomposed_share(all, box, 64, world());
  const Case c = cases()[0];
  const Outcome got = distributed(d, c);
  const Outcome want = serial(all, box, c);
  const std::size_t first = first_global(d.particles.size()), n = d.particles.size();
  EXPECT_EQ(world().sum(static_cast<std::int64_t>(differing(got, want, first))), 0);

  Particles ref = all;
  std::vector<std::uint64_t> keys = morton_keys(std::as_const(ref).vec(Field::position), box);
  sort_by_key_and_id(ref, keys);
  const gravity::TreeWalk walk(
      std::as_const(ref).vec(Field::position), std::as_const(ref).real(Field::mass),
      std::as_const(ref).real(Field::smoothing_length), c.config,
      std::as_const(ref).vec(Field::acceleration), grad_h_terms(ref, true));
  tree::Octree t;
  t.build(std::as_const(ref).vec(Field::position), keys, walk.reach(), 1.0, c.config.leaf_size);
  const gravity::Moments mo = gravity::node_moments(t, std::as_const(ref).vec(Field::position),
                                                    std::as_const(ref).real(Field::mass));
  std::vector<tree::Node> groups = walk.split_groups(tree::group_nodes(t, c.config.group_size));
  std::erase_if(groups,
                [&](const tree::Node& g) { return g.last <= first || g.first >= first + n; });
  const std::vector<std::uint8_t> marks = gravity::probe_walks(
      gravity::WalkTree{t.nodes(), &mo}, c.config, true, walk.probes(groups, {}));
  const auto& nodes = t.nodes();
  std::vector<std::int64_t> offsets{0};
  for (const std::int64_t k :
       world().gather_all(std::vector<std::int64_t>{static_cast<std::int64_t>(n)}))
    offsets.push_back(offsets.back() + k);
  const EssentialSize need = essential_size(nodes, marks, offsets, world().rank());
  EXPECT_EQ(got.result.nodes_held, need.nodes);
  EXPECT_EQ(got.result.particles_held, need.particles);
  if (world().root())
    std::printf("%d ranks: rank 0 holds %.3f of the nodes, %.3f of the particles\n", world().size(),
                static_cast<double>(got.result.nodes_held) / static_cast<double>(nodes.size()),
                static_cast<double>(got.result.particles_held) / static_cast<double>(all.size()));
}

// The decomposition report's essential trees for P virtual ranks (analyze decomposition) are
// what a run on P ranks holds: the same cloud, split by particle count, the geometric
// criterion without grad-h terms.
TEST(DistributedGravity, TheDecompositionReportCountsTheRunsEssentialTrees) {
  const Particles all = gravity_cloud(20000, 5);
  const BoundingBox box = bounding_box(all.vec(Field::position));
  const test::Decomposed d = test::decomposed_share(all, box, 64, world());
  Case c = cases()[0];
  c.grad_h = c.relative = false;
  const Outcome got = distributed(d, c);
  DecompositionOptions options;
  options.gravity_config = c.config;
  const std::vector<std::int64_t> unit(all.size(), 1);
  const std::vector<double> support(all.size(), 0.0);
  const std::vector<int> ranks{world().size()};
  const DecompositionReport report = decomposition_report(all, support, unit, ranks, options);
  ASSERT_EQ(report.rows.size(), 1u);
  std::array<double, 2> held{static_cast<double>(got.result.nodes_held),
                             static_cast<double>(got.result.particles_held)};
  world().max(held);
  EXPECT_EQ(report.rows[0].let_nodes_max, static_cast<std::int64_t>(held[0]));
  EXPECT_EQ(report.rows[0].let_particles_max, static_cast<std::int64_t>(held[1]));
}

// A cloud smaller than the rank count's share of key-tree leaves: some ranks own nothing, and
// the tree's top is nearly all of it; results stay the serial ones.
TEST(DistributedGravity, RanksWithoutParticlesChangeNothing) {
  for (std::size_t n : {1u, 40u, 150u}) {
    SCOPED_TRACE(std::to_string(n) + " particles");
    const Particles all = gravity_cloud(n, 9);
    const BoundingBox box = bounding_box(all.vec(Field::position));
    const test::Decomposed d = test::decomposed_share(all, box, 64, world());
    for (const Case& c : cases()) {
      SCOPED_TRACE(c.name);
      const Outcome want = serial(all, box, c);
      const Outcome got = distributed(d, c);
      EXPECT_EQ(world().sum(static_cast<std::int64_t>(
                    differing(got, want, first_global(d.particles.size())))),
                0);
    }
  }
}

}  // namespace
