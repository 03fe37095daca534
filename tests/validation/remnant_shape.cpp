// Shapes of remnants (sph/analysis/remnant_shape.hpp) on bodies of known shape: particles on a
// cubic lattice of spacing d (mass m = rho d^3, density rho, so that (m/rho)^(1/3) = d) filling
//  - an ellipsoid with semi-axes 1 : 0.7 : 0.5 (about 1e4 particles). A uniform solid
//    ellipsoid has second moments a^2/5, b^2/5, c^2/5, so sqrt ratios are its axis ratios;
//  - a sphere, whose surface is 4 pi R^2;
//  - two equal spheres touching at one point: second moments 6/5 R^2 along the line of
//    centres and R^2/5 across (each sphere R^2/5 about its centre plus R^2 from the offset),
//    b/a = sqrt(1/6); volume 2 (4/3 pi R^3); their convex hull is two half balls and a
//    cylinder, (4/3 + 2) pi R^3 = 1.25 times the two spheres.
// The lattice is offset from the bodies' centres by an irrational fraction of d so that no
// lattice plane is tangent to a surface.
#include "sph/analysis/remnant_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>

#include "sph/analysis/remnants.hpp"
#include "sph/core/constants.hpp"

namespace {

using namespace sph;
using analysis::GroupShape;
using analysis::ShapeOptions;
using analysis::ShapeSurface;
constexpr double pi = constants::pi;

struct Cloud {
  std::vector<double> x, y, z, m, d;
  void add(double px, double py, double pz, double mass, double spacing) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    m.push_back(mass);
    d.push_back(spacing);
  }
  std::size_t size() const { return m.size(); }
};

/// Lattice points of spacing d (offset 0.3183 d) inside `inside`, within [-L, L]^3; each of
/// mass rho d^3 and spacing d, moved by up to `jitter` d per axis (seeded).
template <class Inside>
Cloud lattice(double d, double L, Inside inside, double jitter = 0.0, std::uint64_t seed = 1) {
  Cloud c;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = static_cast<int>(std::ceil(L / d)) + 1;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        const double px = (i + 0.3183) * d, py = (j + 0.3183) * d, pz = (k + 0.3183) * d;
        if (!inside(px, py, pz)) continue;
        double jx = 0, jy = 0, jz = 0;
        if (jitter > 0) {
          jx = jitter * d * u(rng);
          jy = jitter * d * u(rng);
          jz = jitter * d * u(rng);
        }
        c.add(px + jx, py + jy, pz + jz, d * d * d, d);
      }
  return c;
}

// Semi-axes 1, 0.7, 0.5; d gives ~1e4 particles: V / d^3 = 1e4.
constexpr double ea = 1.0, eb = 0.7, ec = 0.5;
const double ellipsoid_volume = 4.0 / 3.0 * pi * ea * eb * ec;
const double ellipsoid_d = std::cbrt(ellipsoid_volume / 1e4);
bool in_ellipsoid(double x, double y, double z) {
  return x * x / (ea * ea) + y * y / (eb * eb) + z * z / (ec * ec) <= 1;
}
Cloud ellipsoid(double jitter = 0.0) {
  return lattice(ellipsoid_d, 1.0, in_ellipsoid, jitter);
}

// Two spheres of radius R = 1 centred at x = -1 and x = +1, ~1e4 particles together.
const double pair_d = std::cbrt(2 * 4.0 / 3.0 * pi / 1e4);
Cloud touching_spheres(double jitter = 0.0) {
  return lattice(
      pair_d, 2.0,
      [](double x, double y, double z) {
        return (x + 1) * (x + 1) + y * y + z * z <= 1 || (x - 1) * (x - 1) + y * y + z * z <= 1;
      },
      jitter);
}

GroupShape shape_of(const Cloud& c, const ShapeOptions& o = {}, ShapeSurface* s = nullptr) {
  return analysis::measure_shape(c.x, c.y, c.z, c.m, c.d, o, s);
}

/// Euler characteristic V - E + F of a triangle surface and its number of connected pieces.
std::pair<long, int> topology(const ShapeSurface& s) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<std::uint32_t> parent(s.points.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<std::uint32_t>(i);
  auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[static_cast<std::size_t>(k)],
                          b = t[static_cast<std::size_t>((k + 1) % 3)];
      edges.insert({std::min(a, b), std::max(a, b)});
      parent[find(a)] = find(b);
    }
  int pieces = 0;
  for (std::size_t i = 0; i < parent.size(); ++i)
    pieces += find(static_cast<std::uint32_t>(i)) == i;
  return {static_cast<long>(s.points.size()) - static_cast<long>(edges.size()) +
              static_cast<long>(s.triangles.size()),
          pieces};
}

// The measurement behind the default alpha radius (remnant_shape.hpp): volumes, topology and
// the neck filled between two touching spheres against alpha in spacings. Run with
// --gtest_also_run_disabled_tests to print the table.
TEST(RemnantShape, DISABLED_AlphaScan) {
  const double v2 = 2 * 4.0 / 3.0 * pi;
  for (double jitter : {0.0, 0.25}) {
    const Cloud e = ellipsoid(jitter), s2 = touching_spheres(jitter);
    std::printf("jitter %.2f d: ellipsoid N = %zu, pair N = %zu\n", jitter, e.size(), s2.size());
    std::printf(
        "  k    V_c/V   V/V   chi pieces A/A_ell | pair V/V2  V_c/V2 chi pieces | hull V/V (ell) | "
        "V/V with A d/2 | pair hull V/V2\n");
    for (double k : {0.9, 1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0}) {
      ShapeOptions o;
      o.alpha_spacings = k;
      ShapeSurface se, sp;
      const GroupShape a = shape_of(e, o, &se), b = shape_of(s2, o, &sp);
      const auto [chi_e, pe] = topology(se);
      const auto [chi_p, pp] = topology(sp);
      // Ellipsoid surface area (Knud Thomsen's approximation, 1%): p = 1.6075.
      const double p = 1.6075;
      const double area =
          4 * pi *
          std::pow((std::pow(ea * eb, p) + std::pow(ea * ec, p) + std::pow(eb * ec, p)) / 3, 1 / p);
      std::printf(
          "  %.1f  %.4f  %.4f  %ld  %d  %.4f | %.4f  %.4f  %ld  %d | %.4f | %.4f | %.4f\n", k,
          a.volume_alpha_centres / ellipsoid_volume, a.volume_alpha / ellipsoid_volume, chi_e, pe,
          a.surface_area_alpha / area, b.volume_alpha / v2, b.volume_alpha_centres / v2, chi_p, pp,
          a.volume_hull / ellipsoid_volume,
          (a.volume_alpha_centres + 0.5 * ellipsoid_d * a.surface_area_alpha) / ellipsoid_volume,
          b.volume_hull / v2);
    }
  }
}

// Divergence theorem over the outward triangles: the volume they enclose.
double enclosed_volume(const ShapeSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles) {
    const auto &a = s.points[t[0]], &b = s.points[t[1]], &c = s.points[t[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) /
         6;
  }
  return v;
}

// Axis ratios to 1%: the lattice's second moments differ from the solid's by the boundary
// cells, O(d/c) = 10% of the outermost layer's share (measured: 0.05%). Volumes to 3%: the
// particle-extent offset is first order (measured +0.6% alpha, +2.1% hull; without the offset
// 93% and 94.7%). The surface is one closed sheet, oriented outward: the triangles enclose
// the interior cells' volume (to rounding, 1e-9).
TEST(RemnantShape, LatticeEllipsoidAxesAndVolumes) {
  const Cloud e = ellipsoid();
  ASSERT_NEAR(static_cast<double>(e.size()), 1e4, 100);
  ShapeSurface surface;
  const GroupShape s = shape_of(e, {}, &surface);
  EXPECT_NEAR(s.axis_b_over_a, 0.7, 0.007);
  EXPECT_NEAR(s.axis_c_over_a, 0.5, 0.005);
  EXPECT_NEAR(s.volume_alpha / ellipsoid_volume, 1, 0.03);
  EXPECT_NEAR(s.volume_hull / ellipsoid_volume, 1, 0.03);
  EXPECT_LT(s.volume_alpha_centres, s.volume_alpha);
  EXPECT_NEAR(s.radius_equiv, std::cbrt(ea * eb * ec), 0.01 * std::cbrt(ea * eb * ec));
  EXPECT_NEAR(s.bulk_density, 1.0, 0.03);  // rho = m / d^3 = 1
  EXPECT_DOUBLE_EQ(s.alpha_radius, 2 * ellipsoid_d);
  const auto [chi, pieces] = topology(surface);
  EXPECT_EQ(chi, 2);
  EXPECT_EQ(pieces, 1);
  EXPECT_NEAR(enclosed_volume(surface), s.volume_alpha_centres, 1e-9 * s.volume_alpha_centres);
  // Axes along x, y, z, largest component positive.
  EXPECT_GT(s.axes[0][0], 0.9999);
  EXPECT_GT(s.axes[1][1], 0.9999);
  EXPECT_GT(s.axes[2][2], 0.9999);
}

// A sphere's surface: the alpha surface through the centres lies ~0.3 d inside (area -3.6%
// at R = 16.8 d) and is rougher than the sphere (steps); measured +0.3% for the lattice. 3%
// allows either effect alone.
TEST(RemnantShape, LatticeSphereArea) {
  const double d = std::cbrt(4.0 / 3.0 * pi / 2e4);  // 2e4 particles, R = 1
  const Cloud c =
      lattice(d, 1.0, [](double x, double y, double z) { return x * x + y * y + z * z <= 1; });
  const GroupShape s = shape_of(c);
  EXPECT_NEAR(s.surface_area_alpha / (4 * pi), 1, 0.03);
  EXPECT_NEAR(s.volume_alpha / (4.0 / 3.0 * pi), 1, 0.03);
  EXPECT_NEAR(s.axis_b_over_a, 1, 0.01);
  EXPECT_NEAR(s.axis_c_over_a, 1, 0.01);
}

// A seeded random rotation of the ellipsoid: the axes follow it (dot > 0.999: the lattice's
// anisotropy tilts them by < 0.01 rad) and the ratios and volumes stay within the lattice
// tolerances above.
TEST(RemnantShape, RotatedEllipsoidAxes) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g;
  double q[4];
  double norm = 0;
  for (double& v : q) {
    v = g(rng);
    norm += v * v;
  }
  for (double& v : q) v /= std::sqrt(norm);
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  // Lattice points inside the rotated ellipsoid: R^T p in the ellipsoid.
  const Cloud c = lattice(ellipsoid_d, 1.0, [&](double px, double py, double pz) {
    const double u = R[0][0] * px + R[1][0] * py + R[2][0] * pz;
    const double v = R[0][1] * px + R[1][1] * py + R[2][1] * pz;
    const double t = R[0][2] * px + R[1][2] * py + R[2][2] * pz;
    return in_ellipsoid(u, v, t);
  });
  const GroupShape s = shape_of(c);
  for (int a = 0; a < 3; ++a) {
    double dot = 0;
    for (int k = 0; k < 3; ++k)
      dot += s.axes[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] * R[k][a];
    EXPECT_GT(std::abs(dot), 0.999) << "axis " << a;
    double big = 0;
    for (double v : s.axes[static_cast<std::size_t>(a)])
      big = std::abs(v) > std::abs(big) ? v : big;
    EXPECT_GT(big, 0) << "sign convention, axis " << a;
  }
  EXPECT_NEAR(s.axis_b_over_a, 0.7, 0.007);
  EXPECT_NEAR(s.axis_c_over_a, 0.5, 0.005);
  EXPECT_NEAR(s.volume_alpha / ellipsoid_volume, 1, 0.03);
}

Particles to_particles(const Cloud& c) {
  Particles p(c.size());
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::density, Field::material_id, Field::particle_id})
    p.require(f);
  for (std::size_t i = 0; i < c.size(); ++i) {
    p.vec(Field::position).x[i] = c.x[i];
    p.vec(Field::position).y[i] = c.y[i];
    p.vec(Field::position).z[i] = c.z[i];
    p.real(Field::mass)[i] = c.m[i];
    p.real(Field::density)[i] = c.m[i] / (c.d[i] * c.d[i] * c.d[i]);
    p.real(Field::smoothing_length)[i] = 1.487 * c.d[i];
    p.integer(Field::material_id)[i] = 101;
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
  }
  return p;
}

// Two touching spheres at rest (G = 1: bound) through find_remnants and the shapes: one
// remnant of every particle; b/a = c/a = sqrt(1/6) to 1% (lattice, as above); the alpha
// volume within 3% of the two spheres (the neck adds 0.7% at 2 d; measured +1.2% in all),
// the hull near its 1.25 (measured 1.27; 5%) and so clearly larger.
TEST(RemnantShape, TouchingSpheresThroughFindRemnants) {
  const Cloud c = touching_spheres();
  const Particles p = to_particles(c);
  analysis::RemnantOptions o;
  o.G = 1;
  analysis::RemnantResult r = analysis::find_remnants(p, o);
  ASSERT_EQ(r.table.groups.size(), 1u);
  ASSERT_EQ(r.table.groups[0].n_particles, c.size());
  std::vector<ShapeSurface> surfaces;
  analysis::add_remnant_shapes(p, r, {}, &surfaces);
  ASSERT_TRUE(r.table.groups[0].shape);
  const GroupShape& s = *r.table.groups[0].shape;
  const double v2 = 2 * 4.0 / 3.0 * pi;
  EXPECT_NEAR(s.axis_b_over_a, std::sqrt(1.0 / 6), 0.01 * std::sqrt(1.0 / 6));
  EXPECT_NEAR(s.axis_c_over_a, std::sqrt(1.0 / 6), 0.01 * std::sqrt(1.0 / 6));
  EXPECT_GT(std::abs(s.axes[0][0]), 0.9999);
  EXPECT_NEAR(s.volume_alpha / v2, 1, 0.03);
  EXPECT_NEAR(s.volume_hull / v2, 1.25, 0.05);
  EXPECT_GT(s.volume_hull, 1.15 * s.volume_alpha);
  ASSERT_EQ(surfaces.size(), 1u);
  EXPECT_EQ(topology(surfaces[0]).first, 2);
  // The TSV row carries the columns (nan nowhere).
  const std::string tsv = analysis::format_tsv(r.table);
  EXPECT_NE(tsv.find("\tL_z\taxis_b_over_a\taxis_c_over_a\tvolume_alpha\tvolume_hull\tradius_"
                     "equiv\tbulk_density\n"),
            std::string::npos);
  EXPECT_EQ(tsv.find("nan"), std::string::npos) << tsv;
}

// Degenerate members: none, one, three, coplanar, collinear; no exception, volumes NaN, and
// the writers print them as nan (TSV) and null (JSON).
TEST(RemnantShape, DegenerateInputsGiveNaN) {
  Cloud none, one, three, plane, line;
  one.add(0, 0, 0, 1, 1);
  for (int k = 0; k < 3; ++k) three.add(k, k * k, 0.5 * k, 1, 1);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) plane.add(i, j, 0.5 * i - 0.25 * j, 1, 1);
  for (int i = 0; i < 10; ++i) line.add(i, 2 * i, 3 * i, 1, 1);
  for (const Cloud* c : {&none, &one, &three, &plane, &line}) {
    GroupShape s;
    ShapeSurface surface;
    EXPECT_NO_THROW(s = shape_of(*c, {}, &surface));
    EXPECT_TRUE(std::isnan(s.volume_alpha));
    EXPECT_TRUE(std::isnan(s.volume_hull));
    EXPECT_TRUE(std::isnan(s.radius_equiv));
    EXPECT_TRUE(std::isnan(s.bulk_density));
    EXPECT_TRUE(surface.triangles.empty());
  }
  // Three particles still have axes.
  const GroupShape s3 = shape_of(three);
  EXPECT_TRUE(std::isfinite(s3.axis_b_over_a));
  EXPECT_NEAR(shape_of(line).axis_b_over_a, 0.0, 1e-6);
  analysis::GroupTable t;
  t.kind = "remnants";
  analysis::GroupSummary g;
  g.id = 1;
  g.shape = shape_of(plane);
  t.groups.push_back(g);
  EXPECT_NE(analysis::format_tsv(t).find("\tnan\tnan\tnan\tnan\n"), std::string::npos);
  EXPECT_NE(analysis::format_json(t).find("\"volume_alpha\": null"), std::string::npos);
}

// Four particles: one tetrahedron, inside the alpha shape only if its circumradius is below
// r_alpha; either way no exception and a finite hull volume (1/6 + offset).
TEST(RemnantShape, FourParticles) {
  Cloud c;
  c.add(0, 0, 0, 1, 1);
  c.add(1, 0, 0, 1, 1);
  c.add(0, 1, 0, 1, 1);
  c.add(0, 0, 1, 1, 1);
  const GroupShape s = shape_of(c);
  EXPECT_NEAR(s.volume_hull_centres, 1.0 / 6, 1e-12);
  EXPECT_NEAR(s.volume_alpha_centres, 1.0 / 6, 1e-12);  // circumradius 0.87 < 2
  EXPECT_GT(s.volume_alpha, s.volume_alpha_centres);
}

}  // namespace
