#include "sph/render/sph_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sph::render {

namespace {

constexpr int strip_rows = 8;
constexpr double cells_per_radius = 8;  // sub-cells no larger than an eighth of the radius
constexpr int max_subcells = 128;  // per pixel side: radius below 8/128 px -> whole into a pixel
// From this radius (pixels, one sample per pixel) the samples' sum is the kernel's integral
// times H^2 to 5e-7 (measured for the five kernels, any offset): it is used instead of
// summing, which for a particle far larger than the picture would take longer than the
// picture (a 1e5-pixel particle: 3e10 samples).
constexpr double large_radius = 64;
constexpr long unbounded = 1L << 40;

double dot(const Vec3& a, double x, double y, double z) {
  return a[0] * x + a[1] * y + a[2] * z;
}

/// One particle's footprint in pixel units: centre, radius in the plane, sub-cells per pixel,
/// and how its kernel weighs a point at squared in-plane distance s2 (in units of H^2).
struct Footprint {
  double pu = 0, pv = 0;  ///< centre, pixels from the bottom-left corner
  double radius = 0;      ///< in pixels
  double H2_px = 0;       ///< H^2 in pixels^2
  double qz2 = 0;         ///< (z/H)^2, cross-sections
  double total = 0;       ///< the exact integral of the pixel weights (in pixel-area units)
  int n = 1;              ///< sub-cells per pixel side; 0 = whole into the centre pixel
  bool valid = false;
};

template <bool Slice>
Footprint footprint(const MapParticles& p, std::size_t i, const View& view,
                    const ProjectedKernel& kernel) {
  Footprint f;
  const double dx = p.x[i] - view.centre[0], dy = p.y[i] - view.centre[1],
               dz = p.z[i] - view.centre[2];
  const double px = view.pixel_size();
  const double H = kernel.gamma() * p.smoothing_length[i];
  f.pu = dot(view.right, dx, dy, dz) / px + 0.5 * view.pixels_x;
  f.pv = dot(view.up, dx, dy, dz) / px + 0.5 * view.pixels_y;
  double radius = H;
  if constexpr (Slice) {
    const double w = dot(view.towards, dx, dy, dz);
    if (!(std::abs(w) < H)) return f;
    radius = std::sqrt(H * H - w * w);
    f.qz2 = (w / H) * (w / H);
    // Int_plane W dA = plane_total / H, in pixel-area units (W in m^-3 times m^2 per px^2).
    f.total = kernel.plane_total(std::abs(w) / H) / H / (px * px);
  } else {
    f.total = 1.0 / (px * px);  // the whole kernel: one particle mass per pixel area
  }
  f.radius = radius / px;
  f.H2_px = (H / px) * (H / px);
  if (f.pu + f.radius < 0 || f.pv + f.radius < 0 || f.pu - f.radius > view.pixels_x ||
      f.pv - f.radius > view.pixels_y)
    return f;
  f.n = f.radius * max_subcells < cells_per_radius
            ? 0
            : std::max(1, static_cast<int>(std::ceil(cells_per_radius / f.radius)));
  f.valid = true;
  return f;
}

template <bool Slice>
double weight(const Footprint& f, const ProjectedKernel& kernel, double s2) {
  if constexpr (Slice) {
    return kernel.value_sq(s2 + f.qz2);
  } else {
    return kernel.column_sq(s2);
  }
}

long floor_div(long a, long b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

/// Calls out(pixel_i, pixel_j, w) for every pixel of rows [row_lo, row_hi) the footprint
/// covers, with w its summed sub-cell weights; returns the sum over all covered sub-cells
/// (inside the picture or not) when rows span everything.
template <bool Slice, class Out>
double sweep(const Footprint& f, const ProjectedKernel& kernel, long row_lo, long row_hi,
             long col_lo, long col_hi, Out&& out) {
  const long n = f.n;
  const double dn = f.n, inv_n = 1.0 / dn, inv_H2 = 1.0 / f.H2_px;
  const long ka = std::max(static_cast<long>(std::floor((f.pu - f.radius) * dn)), col_lo * n);
  const long kb = std::min(static_cast<long>(std::floor((f.pu + f.radius) * dn)), col_hi * n - 1);
  const long la = std::max(static_cast<long>(std::floor((f.pv - f.radius) * dn)), row_lo * n);
  const long lb = std::min(static_cast<long>(std::floor((f.pv + f.radius) * dn)), row_hi * n - 1);
  double sum = 0;
  for (long j = floor_div(la, n); j <= floor_div(lb, n); ++j) {
    const long l0 = std::max(la, j * n), l1 = std::min(lb, j * n + n - 1);
    for (long i = floor_div(ka, n); i <= floor_div(kb, n); ++i) {
      const long k0 = std::max(ka, i * n), k1 = std::min(kb, i * n + n - 1);
      double w = 0;
      for (long l = l0; l <= l1; ++l) {
        const double dv = (static_cast<double>(l) + 0.5) * inv_n - f.pv;
        const double dv2 = dv * dv * inv_H2;
        for (long k = k0; k <= k1; ++k) {
          const double du = (static_cast<double>(k) + 0.5) * inv_n - f.pu;
          const double s2 = du * du * inv_H2 + dv2;
          if (s2 < 1.0) w += weight<Slice>(f, kernel, s2);
        }
      }
      if (w > 0) {
        sum += w;
        out(i, j, w);
      }
    }
  }
  return sum;
}

template <bool Slice>
PixelMaps render(const MapParticles& p, const View& view, const ProjectedKernel& kernel) {
  const std::size_t N = p.mass.size();
  const long nx = view.pixels_x, ny = view.pixels_y;
  PixelMaps maps;
  maps.pixels_x = view.pixels_x;
  maps.pixels_y = view.pixels_y;
  const auto npix = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  maps.mass.assign(npix, 0.0);
  const bool with_field = !p.value.empty();
  if (with_field) maps.field.assign(npix, 0.0);
  if (Slice) maps.volume.assign(npix, 0.0);

  // Pass 1: each particle's footprint and the normalisation of its weights.
  std::vector<Footprint> feet(N);
  std::vector<double> scale(N, 0.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < N; ++i) {
    feet[i] = footprint<Slice>(p, i, view, kernel);
    if (!feet[i].valid || feet[i].n == 0) continue;
    const double s =
        large_radius <= feet[i].radius
            ? feet[i].H2_px * (Slice ? kernel.plane_total(std::sqrt(feet[i].qz2)) : 1.0)
            : sweep<Slice>(feet[i], kernel, -unbounded, unbounded, -unbounded, unbounded,
                           [](long, long, double) {});
    if (s > 0)
      scale[i] = feet[i].total / s;
    else
      feet[i].n = 0;  // no sub-cell centre inside it: treat as a point
  }
  // Strips of rows and the particles that touch each, in index order.
  const long strips = (ny + strip_rows - 1) / strip_rows;
  std::vector<std::vector<std::uint32_t>> members(static_cast<std::size_t>(strips));
  for (std::size_t i = 0; i < N; ++i) {
    const auto& f = feet[i];
    if (!f.valid) continue;
    const long lo = std::max(0L, static_cast<long>(std::floor(f.pv - f.radius)));
    const long hi = std::min(ny - 1, static_cast<long>(std::floor(f.pv + f.radius)));
    for (long s = lo / strip_rows; s <= hi / strip_rows && s < strips; ++s)
      members[static_cast<std::size_t>(s)].push_back(static_cast<std::uint32_t>(i));
  }
  // Pass 2: each strip sums its particles in index order.
#pragma omp parallel for schedule(dynamic, 1)
  for (long s = 0; s < strips; ++s) {
    const long row_lo = s * strip_rows, row_hi = std::min(ny, row_lo + strip_rows);
    for (const auto i : members[static_cast<std::size_t>(s)]) {
      const auto& f = feet[i];
      const double m = p.mass[i];
      const double volume = Slice && !p.density.empty() ? m / p.density[i] : 0.0;
      const double f_weight = with_field ? (Slice ? volume : m) * p.value[i] : 0.0;
      auto deposit = [&](long pi, long pj, double w) {
        if (pi < 0 || pi >= nx || pj < row_lo || pj >= row_hi) return;
        const auto k = static_cast<std::size_t>(pj * nx + pi);
        maps.mass[k] += m * w;
        if (with_field) maps.field[k] += f_weight * w;
        if (Slice) maps.volume[k] += volume * w;
      };
      if (f.n == 0) {  // below 1/16 pixel: whole into its centre's pixel
        deposit(static_cast<long>(std::floor(f.pu)), static_cast<long>(std::floor(f.pv)), f.total);
        continue;
      }
      sweep<Slice>(f, kernel, row_lo, row_hi, 0, nx,
                   [&](long pi, long pj, double w) { deposit(pi, pj, w * scale[i]); });
    }
  }
  return maps;
}

}  // namespace

PixelMaps project(const MapParticles& particles, const View& view, const ProjectedKernel& kernel) {
  return render<false>(particles, view, kernel);
}

PixelMaps cross_section(const MapParticles& particles, const View& view,
                        const ProjectedKernel& kernel) {
  return render<true>(particles, view, kernel);
}

}  // namespace sph::render
