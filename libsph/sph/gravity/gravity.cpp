#include "sph/gravity/gravity.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/gravity/fmm.hpp"
#include "sph/gravity/inputs.hpp"
#include "sph/gravity/moments.hpp"
#include "sph/gravity/pair_sums.hpp"
#include "sph/gravity/softening.hpp"
#include "sph/gravity/tree_walk.hpp"
#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/tree/compact.hpp"
#include "sph/tree/octree.hpp"

namespace sph::gravity {
namespace detail {
double support_of(const GravityConfig& cfg, double h) {
  switch (cfg.softening) {
    case SofteningKind::fixed:
      return 3.0 * cfg.epsilon;
    case SofteningKind::cubic_spline:
      return gamma_cubic_spline * h;
    case SofteningKind::wendland_c2:
      return gamma_wendland_c2 * h;
  }
  return 0.0;
}
}  // namespace detail

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

using namespace pairs;
using detail::Inputs;
using detail::support_of;

template <SofteningKind S, PairSoftening P, class C>
GravityResult direct(const Inputs& in, std::span<double> zo_out, double G, Vec3Span acc,
                     std::span<double> pot) {
  GravityResult res;
  const ConstVec3Span x = in.x;
  const std::size_t n = x.x.size();
  std::vector<std::uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  const auto sn = static_cast<std::int64_t>(n);
  const Sinks p = in.sinks();
  if constexpr (with_grad_h<C>) {
    const double t0 = now();
#pragma omp parallel for schedule(dynamic, 64)
    for (std::int64_t ii = 0; ii < sn; ++ii) {
      const auto i = static_cast<std::uint32_t>(ii);
      const double s = sum_dphi_dH<S>(x.x[i], x.y[i], x.z[i], in.H[i], i, x.x.data(), x.y.data(),
                                      x.z.data(), in.mass.data(), ids.data(), n);
      zo_out[i] = zeta_over_omega(in.H[i], s, in.gh->density[i], in.gh->omega[i]);
    }
    res.seconds_grad_h = now() - t0;
  }
  const double t0 = now();
  const detail::PotentialOut out(pot, n);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::int64_t ii = 0; ii < sn; ++ii) {
    const auto i = static_cast<std::uint32_t>(ii);
    if (!in.is_active(i)) continue;
    double ax = 0, ay = 0, az = 0, phi = 0;
    sum_near<S, P, C>(p, i, x.x.data(), x.y.data(), x.z.data(), in.mass.data(), in.H.data(),
                      in.Hw.data(), in.zo.data(), ids.data(), n, ax, ay, az, phi);
    acc.x[i] = G * ax;
    acc.y[i] = G * ay;
    acc.z[i] = G * az;
    out.phi[i] = G * phi;
  }
  res.potential_energy = detail::potential_energy(in, out.phi);
  res.seconds_walk = now() - t0;
  res.particle_interactions = static_cast<std::uint64_t>(n) * (n > 0 ? n - 1 : 0);
  res.near_interactions = res.particle_interactions;
  res.softened_interactions = res.particle_interactions;
  return res;
}

// The tree the walk uses: the step's (its radii refreshed: the same topology and boxes a build
// would give) or one built here.
tree::Octree& walk_tree(ConstVec3Span x, std::span<const double> reach, tree::Octree* shared,
                        const GravityConfig& cfg, tree::Octree& own) {
  if (!shared) {
    own.build(x, reach, 1.0, cfg.leaf_size);
    return own;
  }
  shared->update_radius(reach, 1.0);
  return *shared;
}

// The tree code: the tree, its moments and sink groups, then the walk (tree_walk.hpp).
GravityResult tree_gravity(TreeWalk& walk, ConstVec3Span x, std::span<const double> mass,
                           const GravityConfig& cfg, tree::Octree* shared,
                           std::span<const std::uint8_t> active, Vec3Span acc,
                           std::span<double> pot) {
  if (x.x.empty()) return {};
  const double t0 = now();
  tree::Octree own;
  const tree::Octree& t = walk_tree(x, walk.reach(), shared, cfg, own);
  const Moments mo = node_moments(t, x, mass);
  const std::vector<tree::Node> groups = walk.split_groups(tree::group_nodes(t, cfg.group_size));
  const WalkTree wt{t.nodes(), &mo};
  const double seconds_tree = now() - t0;
  const double seconds_grad_h = walk.zeta(wt, groups);
  GravityResult res = walk.walk(wt, groups, active, acc, pot);
  res.seconds_tree = seconds_tree;
  res.seconds_grad_h = seconds_grad_h;
  res.nodes_held = t.nodes().size();
  res.particles_held = x.x.size();
  return res;
}

// The fast multipole method (sph/gravity/fmm.hpp): the far field from the cells' expansions,
// then each leaf against the leaves the walk left near it, particle by particle, with the same
// split into Newtonian and softened pairs (and grad-h terms) as the tree walk.
template <SofteningKind S, PairSoftening P, class C>
GravityResult fmm_gravity(TreeWalk& walk, const GravityConfig& cfg, tree::Octree* shared,
                          std::span<const std::uint8_t> active, Vec3Span acc, std::span<double> pot,
                          ConstVec3Span prev) {
  GravityResult res;
  const Inputs in = walk.inputs(active);
  const ConstVec3Span x = in.x;
  const std::size_t n = x.x.size();
  if (n == 0) return res;
  double t0 = now();
  tree::Octree own;
  const tree::Octree& t = walk_tree(x, in.reach, shared, cfg, own);
  res.seconds_tree = now() - t0;
  if constexpr (with_grad_h<C>)
    res.seconds_grad_h = walk.zeta(WalkTree{t.nodes(), nullptr},
                                   walk.split_groups(tree::group_nodes(t, cfg.group_size)));
  t0 = now();
  fmm::Opening opening;
  opening.theta = cfg.theta;
  opening.order = cfg.order;
  opening.leaf_size = cfg.fmm_leaf_size;
  opening.accuracy = cfg.accuracy;
  opening.G = cfg.G;
  opening.previous_acc = prev;
  // The far field goes straight into the outputs (without G), the near field is added below.
  const detail::PotentialOut out(pot, n);
  const fmm::FarField far_field = fmm::far_field(t, x, in.mass, opening, in.active, acc, out.phi);
  const auto& nodes = t.nodes();
  const auto& leaves = far_field.near.cells;
  const fmm::NearLists& near_lists = far_field.near;
  const Sinks p = in.sinks();
  const double G = cfg.G;
  std::uint64_t n_near = 0, n_far = 0, n_soft = 0;
  const auto nl = static_cast<std::int64_t>(leaves.size());
#pragma omp parallel reduction(+ : n_near, n_far, n_soft)
  {
    Sources src;
    NearScratch near;
    PointSources far;
#pragma omp for schedule(dynamic, 8)
    for (std::int64_t ll = 0; ll < nl; ++ll) {
      const auto l = static_cast<std::size_t>(ll);
      const tree::Node& leaf = nodes[leaves[l]];
      if (!tree::any_marked(leaf, in.active)) continue;
      src.clear();
      far.clear();
      for (std::uint32_t e = near_lists.near_offset[l]; e < near_lists.near_offset[l + 1]; ++e) {
        const tree::Node& nd = nodes[near_lists.near_cell[e]];
        if (tree::beyond_supports(nd, leaf))  // every pair Newtonian
          far.add(p, nd.first, nd.last);
        else
          src.add(p, nd.first, nd.last, with_grad_h<C>);
      }
      std::uint64_t sinks = 0;
      for (std::uint32_t i = leaf.first; i < leaf.last; ++i) {
        if (!in.is_active(i)) continue;
        ++sinks;
        double ax = 0, ay = 0, az = 0, phi = 0;
        n_soft += sum_particle_pairs<S, P, C>(p, i, src, near, far, ax, ay, az, phi);
        acc.x[i] = G * (ax + acc.x[i]);
        acc.y[i] = G * (ay + acc.y[i]);
        acc.z[i] = G * (az + acc.z[i]);
        out.phi[i] = G * (phi + out.phi[i]);
      }
      n_near += sinks * src.size();
      n_far += sinks * far.size();
    }
  }
  res.potential_energy = detail::potential_energy(in, out.phi);
  res.seconds_walk = now() - t0;
  res.particle_interactions = n_near + n_far;
  res.near_interactions = n_near;
  res.softened_interactions = n_soft;
  res.multipole_interactions = far_field.cell_interactions;
  return res;
}

}  // namespace

GravityResult compute_gravity(ConstVec3Span position, std::span<const double> mass,
                              std::span<const double> h, const GravityConfig& config,
                              Vec3Span acc_out, std::span<double> potential_out,
                              ConstVec3Span previous_acc, const GradHTerms& grad_h,
                              tree::Octree* tree, std::span<const std::uint8_t> active) {
  const std::size_t n = position.x.size();
  if (!active.empty() && active.size() != n)
    throw std::invalid_argument("gravity: the active mask must have one entry per particle");
  TreeWalk walk(position, mass, h, config, previous_acc, grad_h);  // checks the inputs
  detail::check_outputs(n, acc_out, potential_out);
  if (tree && (tree->particle_count() != n || tree->leaf_size() != config.leaf_size))
    throw std::logic_error("gravity: the shared tree does not match the particles (" +
                           std::to_string(tree->particle_count()) + " particles, leaves of " +
                           std::to_string(tree->leaf_size()) + ")");
  if (config.mode == GravityMode::tree)
    return tree_gravity(walk, position, mass, config, tree, active, acc_out, potential_out);
  const Inputs in = walk.inputs(active);
  return detail::with_solver(in, config, [&]<SofteningKind S, PairSoftening P, class C>() {
    if (config.mode == GravityMode::direct)
      return direct<S, P, C>(in, walk.zeta_over_omega(), config.G, acc_out, potential_out);
    return fmm_gravity<S, P, C>(walk, config, tree, active, acc_out, potential_out, previous_acc);
  });
}

std::string solver_problem(const GravityConfig& config) {
  const bool fmm = config.mode == GravityMode::fmm;
  if (fmm && !(config.theta < 1))
    return "opening_angle = " + format_number(config.theta) +
           " must be below 1 for the fmm (cells would overlap their expansions)";
  if (fmm && (config.order < fmm::min_order || config.order > fmm::max_order))
    return "expansion_order = " + std::to_string(config.order) + " must be " +
           std::to_string(fmm::min_order) + " to " + std::to_string(fmm::max_order);
  if (fmm && config.relative_alpha > 0)
    return "relative_criterion = " + format_number(config.relative_alpha) +
           " is the tree's; the fmm takes accuracy";
  if (!(config.accuracy >= 0))
    return "accuracy = " + format_number(config.accuracy) + " must be >= 0";
  if (!fmm && config.accuracy > 0)
    return "accuracy = " + format_number(config.accuracy) +
           " is the fmm's (mode = \"fmm\"); the tree takes relative_criterion";
  return {};
}

std::string describe(const GravityConfig& config) {
  char text[160];
  switch (config.mode) {
    case GravityMode::direct:
      return "direct summation";
    case GravityMode::fmm:
      std::snprintf(text, sizeof text, "fmm, order %d, opening angle %g%s, leaf cells of %u",
                    config.order, config.theta,
                    config.accuracy > 0 ? " and accuracy criterion" : "", config.fmm_leaf_size);
      return text;
    case GravityMode::tree:
      break;
  }
  std::snprintf(text, sizeof text, "tree, opening angle %g%s", config.theta,
                config.relative_alpha > 0 ? " and relative criterion" : "");
  return text;
}

double plummer_equivalent_softening(const GravityConfig& config, double h) {
  switch (config.softening) {
    case SofteningKind::fixed:
      return config.epsilon;
    case SofteningKind::cubic_spline:
      return support_of(config, h) / 2.8;
    case SofteningKind::wendland_c2:
      return support_of(config, h) / 3.0;
  }
  return 0.0;
}

namespace {
void check_time_step_input(std::size_t n, std::span<const double> h, const GravityConfig& config) {
  if (config.softening != SofteningKind::fixed && h.size() != n)
    throw InputError("gravity time step", "smoothing_length: " + std::to_string(h.size()) +
                                              " values for " + std::to_string(n) + " particles");
}

// sqrt(2 eta eps_i / |a_i|), infinity where a = 0 (gravity_time_step's criterion).
double particle_gravity_step(ConstVec3Span acc, std::span<const double> h,
                             const GravityConfig& config, double eta, std::size_t i) {
  const double a = std::sqrt(acc.x[i] * acc.x[i] + acc.y[i] * acc.y[i] + acc.z[i] * acc.z[i]);
  const double eps =
      plummer_equivalent_softening(config, config.softening == SofteningKind::fixed ? 0.0 : h[i]);
  return a > 0 ? std::sqrt(2.0 * eta * eps / a) : std::numeric_limits<double>::infinity();
}
}  // namespace

double gravity_time_step(ConstVec3Span acc, std::span<const double> h, const GravityConfig& config,
                         double eta) {
  const std::size_t n = acc.x.size();
  check_time_step_input(n, h, config);
  double dt = std::numeric_limits<double>::infinity();
  const auto sn = static_cast<std::int64_t>(n);
#pragma omp parallel for reduction(min : dt)
  for (std::int64_t ii = 0; ii < sn; ++ii)
    dt = std::min(dt, particle_gravity_step(acc, h, config, eta, static_cast<std::size_t>(ii)));
  return dt;
}

void gravity_time_steps(ConstVec3Span acc, std::span<const double> h, const GravityConfig& config,
                        double eta, std::span<double> out, std::span<const std::uint8_t> active) {
  const std::size_t n = acc.x.size();
  check_time_step_input(n, h, config);
  if (out.size() != n || (!active.empty() && active.size() != n))
    throw std::invalid_argument("gravity_time_steps: one entry per particle");
  const auto sn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < sn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (active.empty() || active[i]) out[i] = particle_gravity_step(acc, h, config, eta, i);
  }
}

}  // namespace sph::gravity
