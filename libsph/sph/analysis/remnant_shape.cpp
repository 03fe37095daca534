#include "sph/analysis/remnant_shape.hpp"

#include <CGAL/Alpha_shape_3.h>
#include <CGAL/Alpha_shape_cell_base_3.h>
#include <CGAL/Alpha_shape_vertex_base_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <utility>

#include "sph/analysis/remnants.hpp"
#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"

namespace sph::analysis {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using VertexBase = CGAL::Alpha_shape_vertex_base_3<
    Kernel, CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Kernel>>;
using CellBase = CGAL::Alpha_shape_cell_base_3<Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using AlphaShape = CGAL::Alpha_shape_3<Delaunay>;
using Mesh = CGAL::Surface_mesh<Point>;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Principal axes of the mass-weighted second moments about the centre of mass (header).
void second_moments(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                    std::span<const double> m, GroupShape& s) {
  const std::size_t n = m.size();
  double M = 0, c[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    M += m[i];
    c[0] += m[i] * x[i];
    c[1] += m[i] * y[i];
    c[2] += m[i] * z[i];
  }
  if (!(M > 0)) return;
  for (double& v : c) v /= M;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double d[3] = {x[i] - c[0], y[i] - c[1], z[i] - c[2]};
    for (int j = 0; j < 3; ++j)
      for (int k = j; k < 3; ++k) S(j, k) += m[i] * d[j] * d[k];
  }
  for (int j = 0; j < 3; ++j)
    for (int k = j + 1; k < 3; ++k) S(k, j) = S(j, k);
  S /= M;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  if (es.info() != Eigen::Success) return;
  const Eigen::Vector3d lambda = es.eigenvalues();  // ascending
  const double la = std::max(lambda(2), 0.0), lb = std::max(lambda(1), 0.0),
               lc = std::max(lambda(0), 0.0);
  if (!(la > 0)) return;
  s.axis_b_over_a = std::sqrt(lb / la);
  s.axis_c_over_a = std::sqrt(lc / la);
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d u = es.eigenvectors().col(2 - a).normalized();
    Eigen::Index big = 0;
    u.cwiseAbs().maxCoeff(&big);
    if (u(big) < 0) u = -u;
    for (int k = 0; k < 3; ++k)
      s.axes[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] = u(k);
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return nan;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// Volume and area of the regularized alpha shape, and its boundary (header). `dt` is consumed.
void alpha_shape(Delaunay& dt, std::span<const Point> points, std::span<const double> cell_volume,
                 double alpha_radius, GroupShape& s, ShapeSurface* surface) {
  AlphaShape as(dt, alpha_radius * alpha_radius, AlphaShape::REGULARIZED);
  double volume = 0, area = 0;
  for (auto c = as.finite_cells_begin(); c != as.finite_cells_end(); ++c)
    if (as.classify(c) == AlphaShape::INTERIOR)
      volume += CGAL::volume(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                             c->vertex(3)->point());
  std::vector<std::uint32_t> index(points.size(), UINT32_MAX);  // member -> surface point
  std::uint32_t n_surface = 0;
  double outside = 0;  // half the cells of the surface particles (header)
  for (auto f = as.finite_facets_begin(); f != as.finite_facets_end(); ++f) {
    if (as.classify(*f) != AlphaShape::REGULAR) continue;
    // Seen from its interior cell: the facet's vertices and the cell's opposite vertex q.
    auto cell = f->first;
    int i = f->second;
    if (as.classify(cell) != AlphaShape::INTERIOR) {
      const auto other = cell->neighbor(i);
      i = other->index(cell);
      cell = other;
    }
    std::array<std::uint32_t, 3> v{cell->vertex((i + 1) & 3)->info(),
                                   cell->vertex((i + 2) & 3)->info(),
                                   cell->vertex((i + 3) & 3)->info()};
    const Point &p0 = points[v[0]], &p1 = points[v[1]], &p2 = points[v[2]];
    area += std::sqrt(CGAL::squared_area(p0, p1, p2));
    // Outward: the normal (p1 - p0) x (p2 - p0) points away from q (CGAL: POSITIVE when
    // p0 p1 p2 q is a positively oriented tetrahedron, i.e. the normal points towards q).
    if (CGAL::orientation(p0, p1, p2, cell->vertex(i)->point()) == CGAL::POSITIVE)
      std::swap(v[1], v[2]);
    for (auto& k : v) {
      if (index[k] == UINT32_MAX) {
        index[k] = n_surface++;
        outside += 0.5 * cell_volume[k];
        if (surface) surface->points.push_back({points[k].x(), points[k].y(), points[k].z()});
      }
      k = index[k];
    }
    if (surface) surface->triangles.push_back(v);
  }
  s.volume_alpha_centres = volume;
  s.surface_area_alpha = area;
  s.surface_offset = area > 0 ? outside / area : nan;
}

}  // namespace

GroupShape measure_shape(std::span<const double> x, std::span<const double> y,
                         std::span<const double> z, std::span<const double> mass,
                         std::span<const double> spacing, const ShapeOptions& options,
                         ShapeSurface* surface) {
  if (!(options.alpha_spacings > 0) || !std::isfinite(options.alpha_spacings))
    throw InputError("--alpha-spacings",
                     "must be a positive number, got " + std::to_string(options.alpha_spacings));
  GroupShape s;
  if (surface) *surface = {};
  const std::size_t n = mass.size();
  second_moments(x, y, z, mass, s);
  double M = 0;
  for (double m : mass) M += m;
  s.spacing = median(std::vector<double>(spacing.begin(), spacing.end()));
  s.alpha_radius = options.alpha_spacings * s.spacing;
  if (n < 4 || !(s.spacing > 0) || !std::isfinite(s.spacing)) return s;
  std::vector<Point> points;
  points.reserve(n);
  std::vector<double> cell_volume(n);
  for (std::size_t i = 0; i < n; ++i) cell_volume[i] = spacing[i] * spacing[i] * spacing[i];
  std::vector<std::pair<Point, std::uint32_t>> indexed;
  indexed.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    points.emplace_back(x[i], y[i], z[i]);
    indexed.emplace_back(points.back(), static_cast<std::uint32_t>(i));
  }
  try {
    Delaunay dt(indexed.begin(), indexed.end());
    indexed = {};
    if (dt.dimension() < 3) return s;  // coplanar or collinear: no volume
    // The hull first: the alpha shape consumes the triangulation.
    Mesh hull;
    CGAL::convex_hull_3(points.begin(), points.end(), hull);
    s.volume_hull_centres = CGAL::Polygon_mesh_processing::volume(hull);
    s.surface_area_hull = CGAL::Polygon_mesh_processing::area(hull);
    alpha_shape(dt, points, cell_volume, s.alpha_radius, s, surface);
  } catch (const std::exception&) {
    // CGAL's failures (precondition, assertion) give no volumes rather than an abort; the
    // axes, from Eigen, stand.
    s.volume_hull_centres = s.surface_area_hull = s.volume_alpha_centres = nan;
    s.surface_area_alpha = s.surface_offset = nan;
    if (surface) *surface = {};
    return s;
  }
  // The particles' own extent beyond the surfaces through their centres (header): the alpha
  // shape's surface particles' mean half-thickness t, else (no alpha surface) half a spacing.
  const double t = s.surface_offset > 0 ? s.surface_offset : 0.5 * s.spacing;
  s.volume_alpha = s.volume_alpha_centres + s.surface_area_alpha * t;
  s.volume_hull = s.volume_hull_centres + s.surface_area_hull * t;
  s.radius_equiv = std::cbrt(3 * s.volume_alpha / (4 * constants::pi));
  s.bulk_density = s.volume_alpha > 0 ? M / s.volume_alpha : nan;
  return s;
}

GroupShape remnant_shape(const Particles& p, std::span<const std::uint32_t> members,
                         const ShapeOptions& options, ShapeSurface* surface) {
  const auto pos = p.vec(Field::position);
  const auto m = p.real(Field::mass);
  const bool has_rho = p.has(Field::density);
  if (!has_rho && !p.has(Field::smoothing_length))
    throw InputError("SmoothingLengths", "the shape needs Densities or SmoothingLengths");
  if (!has_rho && !(options.eta > 0))
    throw InputError("eta", "must be positive, got " + std::to_string(options.eta));
  const std::size_t n = members.size();
  std::vector<double> x(n), y(n), z(n), mass(n), spacing(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = members[k];
    x[k] = pos.x[i];
    y[k] = pos.y[i];
    z[k] = pos.z[i];
    mass[k] = m[i];
    spacing[k] = has_rho ? std::cbrt(m[i] / p.real(Field::density)[i])
                         : p.real(Field::smoothing_length)[i] / options.eta;
  }
  return measure_shape(x, y, z, mass, spacing, options, surface);
}

void add_remnant_shapes(const Particles& p, RemnantResult& r, const ShapeOptions& options,
                        std::vector<ShapeSurface>* surfaces) {
  auto& groups = r.table.groups;
  std::vector<std::vector<std::uint32_t>> members(groups.size());
  for (std::size_t i = 0; i < r.remnant_id.size(); ++i) {
    const std::int64_t id = r.remnant_id[i];
    if (id >= 1 && static_cast<std::size_t>(id) <= groups.size())
      members[static_cast<std::size_t>(id - 1)].push_back(static_cast<std::uint32_t>(i));
  }
  if (surfaces) surfaces->assign(groups.size(), {});
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto id = static_cast<std::size_t>(groups[k].id);
    const auto& mem = id >= 1 && id <= members.size() ? members[id - 1] : members[k];
    groups[k].shape = remnant_shape(p, mem, options, surfaces ? &(*surfaces)[k] : nullptr);
  }
}

}  // namespace sph::analysis
