#include "sph/gravity/moments.hpp"

#include <cstdint>

namespace sph::gravity {
namespace {
void add_point(Moments& mo, std::size_t k, double m, double dx, double dy, double dz) {
  const double r2 = dx * dx + dy * dy + dz * dz;
  mo.qxx[k] += m * (3 * dx * dx - r2);
  mo.qyy[k] += m * (3 * dy * dy - r2);
  mo.qzz[k] += m * (3 * dz * dz - r2);
  mo.qxy[k] += m * 3 * dx * dy;
  mo.qxz[k] += m * 3 * dx * dz;
  mo.qyz[k] += m * 3 * dy * dz;
}
}  // namespace

void leaf_moments(const tree::Node& nd, std::size_t k, ConstVec3Span x,
                  std::span<const double> mass, Moments& mo) {
  double M = 0, sx = 0, sy = 0, sz = 0;
  for (std::uint32_t i = nd.first; i < nd.last; ++i) {
    M += mass[i];
    sx += mass[i] * x.x[i];
    sy += mass[i] * x.y[i];
    sz += mass[i] * x.z[i];
  }
  const double iM = M > 0 ? 1.0 / M : 0.0;
  // Massless nodes sit at their box centre (they contribute nothing).
  mo.m[k] = M;
  mo.cx[k] = M > 0 ? sx * iM : 0.5 * (nd.lo[0] + nd.hi[0]);
  mo.cy[k] = M > 0 ? sy * iM : 0.5 * (nd.lo[1] + nd.hi[1]);
  mo.cz[k] = M > 0 ? sz * iM : 0.5 * (nd.lo[2] + nd.hi[2]);
  for (std::uint32_t i = nd.first; i < nd.last; ++i)
    add_point(mo, k, mass[i], x.x[i] - mo.cx[k], x.y[i] - mo.cy[k], x.z[i] - mo.cz[k]);
}

void internal_moments(std::span<const tree::Node> nodes, Moments& mo) {
  for (std::size_t k = nodes.size(); k-- > 0;)
    if (!nodes[k].leaf()) internal_moment(nodes, k, mo);
}

void internal_moment(std::span<const tree::Node> nodes, std::size_t k, Moments& mo) {
  const tree::Node& nd = nodes[k];
  double M = 0, sx = 0, sy = 0, sz = 0;
  for (std::uint32_t c = nd.child; c < nd.child + nd.nchild; ++c) {
    M += mo.m[c];
    sx += mo.m[c] * mo.cx[c];
    sy += mo.m[c] * mo.cy[c];
    sz += mo.m[c] * mo.cz[c];
  }
  mo.m[k] = M;
  mo.cx[k] = M > 0 ? sx / M : 0.5 * (nd.lo[0] + nd.hi[0]);
  mo.cy[k] = M > 0 ? sy / M : 0.5 * (nd.lo[1] + nd.hi[1]);
  mo.cz[k] = M > 0 ? sz / M : 0.5 * (nd.lo[2] + nd.hi[2]);
  mo.qxx[k] = mo.qxy[k] = mo.qxz[k] = mo.qyy[k] = mo.qyz[k] = mo.qzz[k] = 0;
  for (std::uint32_t c = nd.child; c < nd.child + nd.nchild; ++c) {
    mo.qxx[k] += mo.qxx[c];
    mo.qxy[k] += mo.qxy[c];
    mo.qxz[k] += mo.qxz[c];
    mo.qyy[k] += mo.qyy[c];
    mo.qyz[k] += mo.qyz[c];
    mo.qzz[k] += mo.qzz[c];
    add_point(mo, k, mo.m[c], mo.cx[c] - mo.cx[k], mo.cy[c] - mo.cy[k], mo.cz[c] - mo.cz[k]);
  }
}

Moments node_moments(const tree::Octree& t, ConstVec3Span x, std::span<const double> mass) {
  const auto& nodes = t.nodes();
  Moments mo;
  mo.resize(nodes.size());
  const auto& leaves = t.leaves();
  const auto nl = static_cast<std::int64_t>(leaves.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t l = 0; l < nl; ++l) {
    const std::size_t k = leaves[static_cast<std::size_t>(l)];
    leaf_moments(nodes[k], k, x, mass, mo);
  }
  internal_moments(nodes, mo);
  return mo;
}

}  // namespace sph::gravity
