// SPH renderings against truth (issue 24): the projected surface density of a uniform sphere
// against its analytic column, the projected mass against the particles' mass, the kernel
// tables against their defining integrals, cross-sections against direct SPH sums, and
// independence of the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sph/kernels/kernels.hpp"
#include "sph/render/projected_kernel.hpp"
#include "sph/render/sph_map.hpp"

namespace {

using sph::kernels::KernelType;
using sph::render::MapParticles;
using sph::render::ProjectedKernel;
using sph::render::View;

struct Cloud {
  std::vector<double> x, y, z, m, h, rho, f;
  MapParticles view() const { return {x, y, z, m, h, f, rho}; }
  void add(double px, double py, double pz, double mass, double hh, double dens = 1.0,
           double value = 0.0) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    m.push_back(mass);
    h.push_back(hh);
    rho.push_back(dens);
    f.push_back(value);
  }
};

/// A uniform sphere of density rho0: a cubic lattice of spacing d inside radius R, masses
/// rho0 d^3, h = 1.2348 d (the scenes' eta), so the interior's SPH density is rho0 to well
/// below 1% and the lattice sphere holds the mass of a sphere of radius R to O(d/R)^2.
Cloud lattice_sphere(double R, double d, double rho0) {
  Cloud c;
  const int n = static_cast<int>(std::ceil(R / d));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        const double x = (i + 0.5) * d, y = (j + 0.5) * d, z = (k + 0.5) * d;
        if (x * x + y * y + z * z < R * R) c.add(x, y, z, rho0 * d * d * d, 1.2348 * d, rho0);
      }
  return c;
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return s;
}

TEST(ProjectedKernel, TablesIntegrateToOne) {
  // The projected kernel over the plane and the cross-sections' totals over z each hold the
  // whole kernel: 2 pi Int column(q) q dq = 1 and Int plane_total(|z|/H) dz / H = 1. Midpoint
  // sums of 20000 intervals of the tabulated (piecewise linear) functions: 1e-6 is the
  // tables' own accuracy (8193 nodes; 2049 in q^2 left 6e-6) plus the quadrature's.
  for (const auto type : sph::kernels::all_kernel_types) {
    const ProjectedKernel k(type);
    double column = 0, plane = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double q = (i + 0.5) / n;
      column += 2 * std::numbers::pi * k.column(q) * q / n;
      plane += 2 * k.plane_total(q) / n;
    }
    EXPECT_NEAR(column, 1.0, 1e-6) << sph::kernels::kernel_name(type);
    EXPECT_NEAR(plane, 1.0, 1e-6) << sph::kernels::kernel_name(type);
    // The value table is the kernel itself: W(0, h) H^3.
    sph::kernels::with_kernel<3>(type, [&](auto kernel) {
      using K = decltype(kernel);
      EXPECT_NEAR(k.value(0.3),
                  sph::kernels::kernel_W<K>(0.3 * K::gamma, 1.0) * std::pow(K::gamma, 3),
                  1e-5 * k.value(0.0));
    });
  }
}

TEST(SphRender, UniformSphereColumnMatchesAnalytic) {
  // Issue 24: the projected surface density of a uniform sphere against 2 rho sqrt(R^2 - r^2)
  // within 2% inside 0.9 R. The lattice's sphere has radius R_eff with N d^3 = 4/3 pi R_eff^3
  // (its mass). What is left is the lattice, not the rendering: a lattice column holds a whole
  // number of particles, so the column steps by one particle (d / chord, 4% at 0.9 R for
  // R/d = 30) where the chord crosses a lattice plane, and the kernel (H = 2.4 d) smooths the
  // steps only partly. Measured worst deviation at 0.9 R: 2.5% (R/d = 30), 2.1% (45), 1.6%
  // (60, used here: 0.9 million particles, 1.5 s); inside 0.8 R it is 1.0%.
  const double R = 1.0, d = R / 60, rho0 = 3000;
  const Cloud c = lattice_sphere(R, d, rho0);
  const double R_eff =
      std::cbrt(3.0 * static_cast<double>(c.m.size()) * d * d * d / (4 * std::numbers::pi));
  View v;
  v.width = 2.4 * R;
  v.pixels_x = v.pixels_y = 120;
  const ProjectedKernel kernel(KernelType::wendland_c2);
  const auto maps = sph::render::project(c.view(), v, kernel);
  double worst = 0;
  int checked = 0;
  const double px = v.pixel_size();
  for (int j = 0; j < v.pixels_y; ++j)
    for (int i = 0; i < v.pixels_x; ++i) {
      const double u = (i + 0.5) * px - 0.5 * v.width, w = (j + 0.5) * px - 0.5 * v.height();
      const double r = std::hypot(u, w);
      if (r > 0.9 * R_eff) continue;
      const double exact = 2 * rho0 * std::sqrt(R_eff * R_eff - r * r);
      const double dev =
          std::abs(maps.mass[static_cast<std::size_t>(j * v.pixels_x + i)] / exact - 1);
      worst = std::max(worst, dev);
      ++checked;
    }
  EXPECT_GT(checked, 6000);  // pi (0.9 * 50)^2 pixels
  EXPECT_LT(worst, 0.02) << "worst relative deviation inside 0.9 R";
  std::printf("uniform sphere: %d pixels inside 0.9 R, worst column deviation %.4f\n", checked,
              worst);
}

TEST(SphRender, ProjectedMassEqualsParticleMass) {
  // Issue 24: total projected mass equals the particle mass to 1e-6, also for particles much
  // smaller than a pixel (down to 1e-3 pixel) and much larger (40 pixels), and for particles
  // centred on pixel corners and edges. The weights are normalised per particle, so what is
  // left is rounding (measured ~1e-15).
  Cloud c;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-0.4, 0.4), logh(-3, std::log10(40.0));
  const double px = 1.0 / 64;
  for (int i = 0; i < 3000; ++i)
    c.add(pos(rng), pos(rng), pos(rng), 1.0 + 0.001 * i, px * std::pow(10.0, logh(rng)) / 1.94);
  c.add(0.0, 0.0, 0.0, 5.0, 1e-3 * px);      // on a pixel corner
  c.add(0.5 * px, 0.0, 0.0, 5.0, 0.3 * px);  // on an edge
  View v;
  v.width = 2.0;  // every footprint inside: the largest is 0.4 + 40 px < 1
  v.pixels_x = v.pixels_y = 128;
  const auto maps = sph::render::project(c.view(), v, ProjectedKernel(KernelType::cubic_spline));
  const double projected = sum(maps.mass) * v.pixel_size() * v.pixel_size();
  EXPECT_NEAR(projected / sum(c.m), 1.0, 1e-6);
}

TEST(SphRender, PixelWeightsAreThePixelIntegralsOfTheKernel) {
  // One particle: each pixel's share against the projected kernel integrated over that pixel
  // by a 400 x 400 midpoint rule written here (error ~1e-5). The renderer's sub-cells are an
  // eighth of the radius or smaller: 1% of the particle's mass is the tolerance (measured
  // worst 0.3% at 2.3 px, 2e-4 at 7 px).
  // Centred on a pixel corner, symmetry gives each of the four pixels a quarter exactly.
  const ProjectedKernel kernel(KernelType::wendland_c2);
  for (const double radius_px : {0.5, 2.3, 7.0}) {
    for (const double offset : {0.0, 0.37}) {
      Cloud c;
      View v;
      v.width = 32;  // 1 m pixels
      v.pixels_x = v.pixels_y = 32;
      c.add(offset, 0.5 * offset, 0.0, 1.0, radius_px / kernel.gamma());
      const auto maps = sph::render::project(c.view(), v, kernel);
      double worst = 0, total = 0;
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i) {
          double ref = 0;
          if (std::hypot(i + 0.5 - 16 - offset, j + 0.5 - 16 - 0.5 * offset) > radius_px + 1) {
            worst = std::max(worst, std::abs(maps.mass[static_cast<std::size_t>(j * 32 + i)]));
            continue;  // beyond the kernel: the renderer must leave it empty
          }
          const int n = 400;
          for (int b = 0; b < n; ++b)
            for (int a = 0; a < n; ++a) {
              const double u = i - 16 + (a + 0.5) / n - offset,
                           w = j - 16 + (b + 0.5) / n - 0.5 * offset;
              ref +=
                  kernel.column(std::hypot(u, w) / radius_px) / (radius_px * radius_px) / (n * n);
            }
          total += ref;
          worst = std::max(worst, std::abs(maps.mass[static_cast<std::size_t>(j * 32 + i)] - ref));
        }
      EXPECT_NEAR(total, 1.0, 1e-3) << "reference quadrature";
      EXPECT_LT(worst, 0.01) << "radius " << radius_px << " px, offset " << offset;
      if (offset == 0.0) {
        for (const int k : {15 * 32 + 15, 15 * 32 + 16, 16 * 32 + 15, 16 * 32 + 16})
          EXPECT_NEAR(maps.mass[static_cast<std::size_t>(k)],
                      radius_px < 1 ? 0.25 : maps.mass[15 * 32 + 15], 1e-12);
      }
      std::printf("radius %.1f px offset %.2f: worst pixel weight error %.2e\n", radius_px, offset,
                  worst);
    }
  }
}

TEST(SphRender, ParticleFarLargerThanThePictureIsQuickAndExact) {
  // A zoom into one particle (radius 1e5 pixels): summing its 3e10 samples would take minutes;
  // beyond 64 pixels the renderer takes the kernel's integral instead (the samples' sum agrees
  // with it to 5e-7) and sweeps only the picture. Each pixel is then the kernel at its centre:
  // m column(r/H)/H^2 and m W(r, h), to 1e-6 relative (the tables' interpolation).
  const ProjectedKernel kernel(KernelType::wendland_c2);
  Cloud c;
  const double h = 1e5 / kernel.gamma();  // H = 1e5 pixels of 1 m
  c.add(3e4, -2e4, 1e4, 7.0, h, 1.0);
  View v;
  v.width = 64;
  v.pixels_x = v.pixels_y = 64;
  const auto proj = sph::render::project(c.view(), v, kernel);
  const auto cut = sph::render::cross_section(c.view(), v, kernel);
  const double H = kernel.gamma() * h;
  for (const int k : {0, 31 * 64 + 17, 64 * 64 - 1}) {
    const double u = (k % 64 + 0.5) - 32, w = (k / 64 + 0.5) - 32;
    const double R = std::hypot(u - 3e4, w + 2e4);
    EXPECT_NEAR(proj.mass[static_cast<std::size_t>(k)] / (7.0 * kernel.column(R / H) / (H * H)),
                1.0, 1e-6);
    const double r = std::hypot(R, 1e4);
    EXPECT_NEAR(cut.mass[static_cast<std::size_t>(k)] /
                    (7.0 * sph::kernels::kernel_W<sph::kernels::WendlandC2<3>>(r, h)),
                1.0, 1e-6);
  }
  // Whole inside a picture, such a particle (radius 100 pixels) keeps its mass to 1e-6 (the
  // issue's bound; measured 6.5e-8).
  Cloud inside;
  inside.add(3.3, -1.7, 0.0, 5.0, 100.0 / kernel.gamma());
  View big;
  big.width = 256;
  big.pixels_x = big.pixels_y = 256;
  const auto whole = sph::render::project(inside.view(), big, kernel);
  EXPECT_NEAR(sum(whole.mass) / 5.0, 1.0, 1e-6);
}

TEST(SphRender, CrossSectionMatchesDirectSum) {
  // A cross-section's pixel is the pixel average of sum m W; with pixels of h/8 it equals the
  // direct sum at the pixel centre to O((pixel/h)^2) ~ 1e-2 of the local curvature term, well
  // within 5e-3 of the central density. Interior density of the lattice within 1% of rho0
  // (the lattice's SPH density error with eta = 1.2348 is ~1e-3).
  const double R = 1.0, d = R / 12, rho0 = 2000;
  const Cloud c = lattice_sphere(R, d, rho0);
  View v;
  v.width = 2.4 * R;
  v.pixels_x = v.pixels_y = static_cast<int>(std::ceil(v.width / (1.2348 * d / 8)));
  v.centre = {0, 0, 0.01 * R};
  const auto maps =
      sph::render::cross_section(c.view(), v, ProjectedKernel(KernelType::wendland_c2));
  double worst = 0, interior_worst = 0;
  const double px = v.pixel_size();
  for (int j = 0; j < v.pixels_y; j += 7)
    for (int i = 0; i < v.pixels_x; i += 7) {
      const double u = (i + 0.5) * px - 0.5 * v.width, w = (j + 0.5) * px - 0.5 * v.height();
      double direct = 0;
      for (std::size_t p = 0; p < c.m.size(); ++p) {
        const double r = std::sqrt(std::pow(c.x[p] - u, 2) + std::pow(c.y[p] - w, 2) +
                                   std::pow(c.z[p] - v.centre[2], 2));
        direct += c.m[p] * sph::kernels::kernel_W<sph::kernels::WendlandC2<3>>(r, c.h[p]);
      }
      const double pixel = maps.mass[static_cast<std::size_t>(j * v.pixels_x + i)];
      worst = std::max(worst, std::abs(pixel - direct) / rho0);
      if (std::hypot(u, w) < 0.6 * R)
        interior_worst = std::max(interior_worst, std::abs(pixel / rho0 - 1));
    }
  EXPECT_LT(worst, 5e-3);
  EXPECT_LT(interior_worst, 0.01);
  // The normalising sum (m/rho) W is 1 inside the body.
  EXPECT_NEAR(maps.volume[static_cast<std::size_t>((v.pixels_y / 2) * v.pixels_x + v.pixels_x / 2)],
              1.0, 0.01);
}

TEST(SphRender, IndependentOfThreadCount) {
  Cloud c;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-1, 1), hh(0.005, 0.2);
  for (int i = 0; i < 20000; ++i) c.add(pos(rng), pos(rng), pos(rng), 1.0, hh(rng), 1.0, pos(rng));
  View v;
  v.width = 2.5;
  v.pixels_x = 160;
  v.pixels_y = 96;
  const ProjectedKernel k(KernelType::wendland_c4);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = sph::render::project(c.view(), v, k);
  const auto slice_one = sph::render::cross_section(c.view(), v, k);
  omp_set_num_threads(std::max(2, threads));
  const auto many = sph::render::project(c.view(), v, k);
  const auto slice_many = sph::render::cross_section(c.view(), v, k);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.mass, many.mass);
  EXPECT_EQ(one.field, many.field);
  EXPECT_EQ(slice_one.mass, slice_many.mass);
  EXPECT_EQ(slice_one.field, slice_many.field);
}

}  // namespace
