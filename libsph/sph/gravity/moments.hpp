#pragma once
// The tree code's node moments: mass, centre of mass and traceless quadrupole of every node,
// leaves from their particles, parents from their children by the parallel-axis theorem,
//   Q_parent = sum_c [Q_c + M_c (3 d d - |d|^2 I)],  d = com_c - com_parent.
// Leaves and parents are separate steps so that, over MPI ranks, each leaf's owner computes
// it and every rank combines the parents the same way (parallel/rank_tree.hpp).
#include <cstddef>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/tree/octree.hpp"

namespace sph::gravity {

struct Moments {
  std::vector<double> m, cx, cy, cz, qxx, qxy, qxz, qyy, qyz, qzz;
  void resize(std::size_t n) {
    for (auto* v : {&m, &cx, &cy, &cz, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz}) v->assign(n, 0.0);
  }
};

/// Node k's moments (a leaf, its particles nd.first .. nd.last of `x` and `mass`) into `mo`
/// (whose entries k are zero). A massless node sits at its box centre.
void leaf_moments(const tree::Node& nd, std::size_t k, ConstVec3Span x,
                  std::span<const double> mass, Moments& mo);
/// Every internal node's moments from its children's (children after parents in `nodes`;
/// the internal entries of `mo` zero).
void internal_moments(std::span<const tree::Node> nodes, Moments& mo);
/// Internal node k's moments from its children's (its entries overwritten).
void internal_moment(std::span<const tree::Node> nodes, std::size_t k, Moments& mo);
/// Every node of `t`.
Moments node_moments(const tree::Octree& t, ConstVec3Span x, std::span<const double> mass);

}  // namespace sph::gravity
