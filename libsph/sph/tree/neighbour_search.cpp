#include "sph/tree/neighbour_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sph/core/error.hpp"

namespace sph::tree {
namespace {

// Radii are inflated by this relative margin in the box tests, so that rounding in the
// box-distance lower bound (computed differently from the caller's x_i - x_j, notably with
// periodic images) can never drop a true neighbour. The cost is a negligible number of extra
// candidates; exactness of the physics' own test is untouched.
constexpr double margin = 1.0 + 1e-12;

const char* axis_name(int c) {
  return c == 0 ? "x" : (c == 1 ? "y" : "z");
}

}  // namespace

void NeighbourSearch::build(ConstVec3Span position, std::span<const double> h,
                            double support_factor) {
  pos_ = position;
  h_ = h;
  factor_ = support_factor;
  if (h.size() != position.x.size())
    throw InputError("neighbour search", "smoothing lengths: " + std::to_string(h.size()) +
                                             " values for " + std::to_string(position.x.size()) +
                                             " particles");
  if (shared_) {
    if (shared_->particle_count() != position.x.size() || shared_->leaf_size() != leaf_size_)
      throw std::logic_error(
          "neighbour search: the shared tree holds " + std::to_string(shared_->particle_count()) +
          " particles in leaves of " + std::to_string(shared_->leaf_size()) + ", not " +
          std::to_string(position.x.size()) + " in leaves of " + std::to_string(leaf_size_));
    shared_->update_radius(h, support_factor);
  } else {
    own_tree_.build(position, h, support_factor, leaf_size_);
  }
  make_groups();
  check_periodic();
}

void NeighbourSearch::refit(ConstVec3Span position, std::span<const double> h,
                            double support_factor) {
  pos_ = position;
  h_ = h;
  factor_ = support_factor;
  mutable_tree().refit(position, h, support_factor);
  make_groups();
  check_periodic();
}

void NeighbourSearch::update_support(std::span<const double> h, double support_factor) {
  h_ = h;
  factor_ = support_factor;
  mutable_tree().update_radius(h, support_factor);
  refresh_group_radius(groups_, h, support_factor);
  check_periodic();
}

void NeighbourSearch::make_groups() {
  if (group_size_ == 0) {
    groups_.clear();
    for (const auto l : tree().leaves()) groups_.push_back(tree().nodes()[l]);
  } else {
    groups_ = group_nodes(tree(), group_size_);
  }
  groups_ = split_mixed_groups(std::move(groups_), pos_, h_, factor_, split_ratio_);
}

void NeighbourSearch::check_periodic() const {
  if (!boundary_.any_periodic() || tree().nodes().empty()) return;
  const std::size_t n = pos_.x.size();
  const Node& root = tree().nodes().front();
  for (int c = 0; c < 3; ++c) {
    if (!boundary_.periodic[c]) continue;
    const double lo = boundary_.lo[c], L = boundary_.length[c];
    if (!(L > 0))
      throw InputError("neighbour search", std::string("periodic box length along ") +
                                               axis_name(c) + " is " + std::to_string(L) +
                                               ", must be positive");
    // Positions must be wrapped into [lo, lo + L] for the image tests to hold.
    if (root.lo[c] < lo || root.hi[c] > lo + L) {
      const auto p = pos_[c];
      for (std::size_t i = 0; i < n; ++i)
        if (p[i] < lo || p[i] > lo + L) {
          std::ostringstream m;
          m << "particle " << i << " lies outside the periodic box along " << axis_name(c)
            << ": position " << p[i] << ", box [" << lo << ", " << lo + L
            << "]; wrap positions before the neighbour search";
          throw InputError("neighbour search", m.str());
        }
    }
    // H < L/2 makes the minimum image the only image within H (see boundary.hpp).
    if (root.h_max >= 0.5 * L) {
      std::size_t worst = 0;
      for (std::size_t i = 1; i < n; ++i)
        if (h_[i] > h_[worst]) worst = i;
      std::ostringstream m;
      m << "support radius H = " << factor_ * h_[worst] << " of particle " << worst
        << " (h = " << h_[worst] << ") is not below half the periodic box length along "
        << axis_name(c) << " (L/2 = " << 0.5 * L << ")";
      throw InputError("neighbour search", m.str());
    }
  }
}

void NeighbourSearch::candidates(std::size_t g, NeighbourMode mode, std::vector<std::uint32_t>& out,
                                 std::vector<std::uint32_t>& stack) const {
  out.clear();
  stack.clear();
  const auto& nodes = tree().nodes();
  const Node& grp = groups_[g];
  const double hg = grp.h_max * margin;
  const bool gather = mode == NeighbourMode::gather;
  const auto px = pos_.x, py = pos_.y, pz = pos_.z;
  const Boundary& b = boundary_;
  // Group box centre and half width (with a relative widening far below `margin`, so that
  // rounding in them never shrinks the box).
  std::array<double, 3> gc{}, gw{};
  for (int c = 0; c < 3; ++c) {
    gc[c] = 0.5 * (grp.lo[c] + grp.hi[c]);
    gw[c] = 0.5 * (grp.hi[c] - grp.lo[c]) * (1 + 1e-15) +
            1e-15 * std::max(std::abs(grp.lo[c]), std::abs(grp.hi[c]));
  }
  stack.push_back(0);
  while (!stack.empty()) {
    const Node& nd = nodes[stack.back()];
    stack.pop_back();
    const double r = gather ? hg : std::max(hg, nd.h_max * margin);
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double gap = b.interval_gap(grp.lo[c], grp.hi[c], nd.lo[c], nd.hi[c], c);
      d2 += gap * gap;
    }
    if (d2 >= r * r) continue;
    // Whole node within reach: its farthest point from the group box (direct separation, an
    // upper bound of every per-particle gap below, images included) is closer than hg, which
    // every particle's test radius is at least. Take its range as is: the same candidates,
    // in the same order, without the per-particle tests.
    double f2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double far = std::max(grp.hi[c] - nd.lo[c], nd.hi[c] - grp.lo[c]);
      f2 += far * far;
    }
    if (f2 < hg * hg) {
      for (std::uint32_t j = nd.first; j < nd.last; ++j) out.push_back(j);
      continue;
    }
    if (nd.leaf()) {
      // Point-to-group-box distance is a lower bound of |r_ij| for every i in the group:
      // max(0, |x_j - c| - w) per axis with c, w the box centre and half width, the minimum
      // image of x_j - c on periodic axes (equal to Boundary::point_gap up to rounding, which
      // `margin` covers). Branch-free: every j is written, the count advances if it passes.
      std::size_t k = out.size();
      out.resize(k + nd.count());
      std::uint32_t* o = out.data();
      for (std::uint32_t j = nd.first; j < nd.last; ++j) {
        const double gx = std::max(0.0, std::abs(b.min_image(px[j] - gc[0], 0)) - gw[0]);
        const double gy = std::max(0.0, std::abs(b.min_image(py[j] - gc[1], 1)) - gw[1]);
        const double gz = std::max(0.0, std::abs(b.min_image(pz[j] - gc[2], 2)) - gw[2]);
        const double rj = gather ? hg : std::max(hg, factor_ * h_[j] * margin);
        o[k] = j;
        k += gx * gx + gy * gy + gz * gz < rj * rj ? 1u : 0u;
      }
      out.resize(k);
    } else {
      // Push children in reverse so that they are visited, and candidates emitted, in
      // ascending particle order.
      for (std::uint32_t ch = nd.child + nd.nchild; ch-- > nd.child;) stack.push_back(ch);
    }
  }
}

std::vector<std::uint32_t> NeighbourSearch::neighbours_of(std::array<double, 3> point,
                                                          double radius) const {
  std::vector<std::uint32_t> out;
  const auto& nodes = tree().nodes();
  if (nodes.empty()) return out;
  const Boundary& b = boundary_;
  const double r2 = radius * radius;
  const double rm = radius * margin;
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const Node& nd = nodes[stack.back()];
    stack.pop_back();
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double gap = b.point_gap(point[c], nd.lo[c], nd.hi[c], c);
      d2 += gap * gap;
    }
    if (d2 >= rm * rm) continue;
    if (nd.leaf()) {
      for (std::uint32_t j = nd.first; j < nd.last; ++j) {
        const double dx = b.min_image(point[0] - pos_.x[j], 0);
        const double dy = b.min_image(point[1] - pos_.y[j], 1);
        const double dz = b.min_image(point[2] - pos_.z[j], 2);
        if (dx * dx + dy * dy + dz * dz < r2) out.push_back(j);
      }
    } else {
      for (std::uint32_t ch = nd.child + nd.nchild; ch-- > nd.child;) stack.push_back(ch);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::vector<std::uint32_t>> brute_force_neighbours(ConstVec3Span position,
                                                               std::span<const double> h,
                                                               double support_factor,
                                                               NeighbourMode mode,
                                                               const Boundary& boundary) {
  const std::size_t n = position.x.size();
  std::vector<std::vector<std::uint32_t>> result(n);
  const bool gather = mode == NeighbourMode::gather;
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const double hi = support_factor * h[i];
    auto& list = result[i];
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = boundary.min_image(position.x[i] - position.x[j], 0);
      const double dy = boundary.min_image(position.y[i] - position.y[j], 1);
      const double dz = boundary.min_image(position.z[i] - position.z[j], 2);
      const double r = gather ? hi : std::max(hi, support_factor * h[j]);
      if (dx * dx + dy * dy + dz * dz < r * r) list.push_back(static_cast<std::uint32_t>(j));
    }
  }
  return result;
}

}  // namespace sph::tree
