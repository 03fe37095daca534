#pragma once
// Shapes of remnants (issue 24): axis ratios, volumes and surface of one remnant's particles.
//  - Axes: the mass-weighted second-moment tensor about the centre of mass,
//      S_jk = sum m (x_j - X_j)(x_k - X_k) / M,
//    eigen-decomposed (Eigen's SelfAdjointEigenSolver); axis lengths are proportional to
//    sqrt(eigenvalue), a >= b >= c (a uniform solid ellipsoid has S = diag(a^2, b^2, c^2) / 5,
//    so b/a and c/a are its axis ratios exactly). Each unit axis has its component of largest
//    magnitude positive, so that the answer is reproducible.
//  - Alpha shape (CGAL Alpha_shape_3 over the Delaunay triangulation of the members, exact
//    predicates and inexact constructions, REGULARIZED mode): the union of the Delaunay cells
//    whose circumradius is below the alpha radius r_alpha = alpha_spacings * d, d the typical
//    particle spacing (the members' median of (m/rho)^(1/3), or of h/eta without Densities).
//    Its volume is the sum of the interior cells' volumes, its area that of its regular facets
//    (one interior and one exterior cell). Why 2 d (measured, tests/validation/
//    remnant_shape.cpp, DISABLED_AlphaScan: a cubic lattice filling an ellipsoid and two
//    touching spheres, exact and jittered by 0.25 d): 2 d is the smallest multiple tried (0.9,
//    1, 1.2, 1.5, 2, ...) at which every case's surface is one closed sheet (Euler
//    characteristic 2: no cavity, tunnel or pinch; at 1.5 d the exact lattice pair has 12); a
//    cubic lattice's own cells have circumradius sqrt(3)/2 d, its stepped curved boundary needs
//    more. Larger alpha fills concavities of size ~ r_alpha: the neck between two touching
//    spheres of 10.6 spacings' radius adds 0.7% of their volume at 2 d, 2% at 3 d (the convex
//    hull: 25%).
//  - Convex hull: CGAL convex_hull_3 into a Surface_mesh, Polygon_mesh_processing::volume and
//    ::area.
//  - Particle extent: both surfaces pass through the outermost particle centres, inside the
//    body the particles fill (a particle stands for a cell of volume V_i = m_i/rho_i; the
//    convex hull of a 1e4-particle lattice ellipsoid holds 94.7% of it, the alpha shape 93%).
//    Both volumes are offset outward by the same t, to first order in Steiner's formula
//      V(t) = V + A t + O(t^2)          (the O(t^2) term, M t^2 with M the integrated mean
//                                        curvature, is 3 (t/R)^2 of V for a sphere: < 0.5%
//                                        at 1e4 particles),
//    V_alpha = V_alpha,c + A_alpha t and V_hull = V_hull,c + A_hull t, with t the local half
//    thickness of the surface particles' cells averaged over the alpha surface:
//      t = (1/2) sum_{i on the alpha surface} V_i / A_alpha,   so V_alpha = V_alpha,c + sum V_i / 2
//    (each surface particle's cell reaches half its thickness normal to the surface beyond its
//    centre: its volume over its share of the area). For one layer of cubic cells t = d/2, the
//    plain V + A d/2. Why not d/2 itself (measured): the outermost particles are not one layer
//    at depth d/2. Cut from a lattice they lie at all depths from 0 to d and the surface
//    through them is 0.3 d deep (V + A d/2 gave +5% on the lattice ellipsoid); icgen's
//    stretched-equal-area shells are thinner along the surface than across it, the outer
//    shell lies 0.86 d deep (V + A d/2 gave -6% on the relaxed 5e4-particle Mars-mass
//    target). The half cells give +0.6% and -1.7%: the surface particles per unit area say how
//    thick their layer is. The hull takes the alpha surface's t (its own vertices are only
//    the extreme points; its bridged concavities are the alpha shape's business).
//    surface_area_alpha is the area of the surface through the centres (not offset).
//  - radius_equiv = (3 V_alpha / 4 pi)^(1/3), bulk_density = M / V_alpha.
// Cost (measured on the 5e4-per-body giant impact, two remnants of 5e4 particles): 1.9 s and
// 110 MB in all, against 0.6 s for finding the remnants; the Delaunay triangulation and its
// alpha spectrum dominate.
// Fewer than 4 members, or all coplanar: volumes, areas, radius and density are NaN (no
// exception escapes from CGAL: a CGAL failure gives NaN too). The computation is serial and
// sums in a fixed order, so results do not depend on the thread count.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/analysis/group_summary.hpp"
#include "sph/core/particles.hpp"

namespace sph::analysis {

struct RemnantResult;

struct ShapeOptions {
  /// Alpha radius in typical particle spacings (see above for why 2).
  double alpha_spacings = 2.0;
  /// Spacing from smoothing lengths when there are no Densities: d = h / eta (SWIFT's
  /// h = eta (m/rho)^(1/3); sphrun's and icgen's default eta).
  double eta = 1.487;
};

/// The alpha shape's boundary: its regular facets, each oriented outward (counter-clockwise
/// seen from outside), over the members' positions they use.
struct ShapeSurface {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// The shape of particles at (x, y, z) with masses `mass` and spacings `spacing` (m/rho)^(1/3).
/// With `surface`, the alpha shape's boundary is returned there as well.
GroupShape measure_shape(std::span<const double> x, std::span<const double> y,
                         std::span<const double> z, std::span<const double> mass,
                         std::span<const double> spacing, const ShapeOptions& options = {},
                         ShapeSurface* surface = nullptr);

/// The shape of `members` (Coordinates, Masses; Densities or else SmoothingLengths).
GroupShape remnant_shape(const Particles& particles, std::span<const std::uint32_t> members,
                         const ShapeOptions& options = {}, ShapeSurface* surface = nullptr);

/// Sets the shape of every remnant in `result.table` (members by `result.remnant_id`); with
/// `surfaces`, each remnant's boundary too (in table order).
void add_remnant_shapes(const Particles& particles, RemnantResult& result,
                        const ShapeOptions& options = {},
                        std::vector<ShapeSurface>* surfaces = nullptr);

}  // namespace sph::analysis
