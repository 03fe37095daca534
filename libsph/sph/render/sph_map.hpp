#pragma once
// SPH fields on a pixel grid, as SPLASH renders them (Price 2007, PASA 24, 159, sec. 4):
// every particle's kernel is integrated over the pixels it covers, not sampled at their
// centres, so a particle smaller than a pixel keeps its mass and a picture's total equals the
// particles' (projection) exactly.
//
//   projection   Sigma(pixel) = sum_i m_i <F_i>_pixel, F_i = Int W_i dz the projected kernel
//                (surface density, kg/m^2); with a field f also sum_i m_i f_i <F_i>, so that
//                the ratio is the mass-weighted mean of f along the line of sight.
//   cross-section through a plane at distance z_i from particle i:
//                rho(pixel) = sum_i m_i <W_i>_pixel and sum_i (m_i/rho_i) f_i <W_i> (the SPH
//                interpolant of f), with sum_i (m_i/rho_i) <W_i> for its normalised form.
// <.>_pixel is the pixel average, by the midpoint rule on sub-cells no larger than an eighth
// of the particle's radius in the plane, then scaled so that the particle's pixel weights sum
// to the exact integral over the plane (1 for the projection, plane_total(z_i/H)/H for the
// cross-section: projected_kernel.hpp); from a radius of 64 pixels the samples' sum is the
// integral itself to 5e-7 and is not summed, so a particle far larger than the picture costs
// only the picture's pixels. A particle of radius below 1/16 pixel goes whole into
// the pixel of its centre.
//
// Reproducible: each pixel sums its particles in index order, whatever the thread count (the
// image is split into strips of rows, each strip summed by one thread).
#include <array>
#include <span>
#include <vector>

#include "sph/render/projected_kernel.hpp"

namespace sph::render {

using Vec3 = std::array<double, 3>;

/// An orthographic view: the picture's centre, its axes (right, up) and the line of sight
/// `towards` the viewer (right x up), its physical width and its pixels.
struct View {
  Vec3 centre{0, 0, 0};
  Vec3 right{1, 0, 0}, up{0, 1, 0}, towards{0, 0, 1};
  double width = 1.0;  ///< metres across
  int pixels_x = 512, pixels_y = 512;
  double pixel_size() const { return width / pixels_x; }
  double height() const { return pixel_size() * pixels_y; }
};

/// The particles a map reads (spans over the same N particles).
struct MapParticles {
  std::span<const double> x, y, z, mass, smoothing_length;
  std::span<const double> value;    ///< optional: the field f
  std::span<const double> density;  ///< cross-sections of f need it
};

/// Per-pixel sums, row-major from the bottom row (pixel (i, j) at index j * pixels_x + i).
struct PixelMaps {
  int pixels_x = 0, pixels_y = 0;
  std::vector<double> mass;    ///< projection: surface density; cross-section: SPH density
  std::vector<double> field;   ///< projection: sum m f <F>; cross-section: sum (m/rho) f <W>
  std::vector<double> volume;  ///< cross-section: sum (m/rho) <W> (empty for projections)
};

/// Project along -towards (the whole line of sight).
PixelMaps project(const MapParticles& particles, const View& view, const ProjectedKernel& kernel);

/// Cut through the plane through view.centre normal to view.towards.
PixelMaps cross_section(const MapParticles& particles, const View& view,
                        const ProjectedKernel& kernel);

}  // namespace sph::render
