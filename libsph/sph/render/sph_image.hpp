#pragma once
// `analyze image` and `analyze movie`: a snapshot's SPH field rendered as a figure
// (sph_map.hpp for the interpolation, figure.hpp for the layout).
//   projection (default): surface density, or with a field the mass-weighted mean of the field
//                         along the line of sight (SPLASH's density-weighted rendering);
//   cross-section (--slice): the SPH density, or the SPH interpolant of a field (normalised by
//                         sum (m/rho) W on request), in the plane.
// The kernel is the one the run used (/Parameters hydro:kernel), else Wendland C2, the
// scenes' default.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sph/io/snapshot.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/render/canvas.hpp"
#include "sph/render/figure.hpp"
#include "sph/render/sph_map.hpp"

namespace sph::render {

struct ImageOptions {
  std::string field;                 ///< "" = surface density (projection) or Densities (slice)
  std::string projection = "xy";     ///< image plane (right, up) when no normal is given
  std::optional<Vec3> normal;        ///< line of sight towards the viewer; overrides projection
  std::optional<std::string> slice;  ///< "z=VALUE" (axis plane) or "VALUE" (along the normal), m
  bool normalise = false;            ///< cross-sections of a field: divide by sum (m/rho) W
  std::optional<Vec3> centre;        ///< default: the centre of mass
  std::optional<double> width;       ///< metres; default: 99% of the particles, plus 10%
  int pixels_x = 800, pixels_y = 0;  ///< 0 = square
  std::optional<bool> log;           ///< unset: logarithmic for positive fields spanning > 100
  std::optional<std::pair<double, double>> range;
  ColourMapName colour_map = ColourMapName::viridis;
  std::optional<kernels::KernelType> kernel;  ///< default: the run's
};

/// The fields a snapshot must hold for these options (for io::ReadOptions::required).
std::vector<Field> fields_needed(const ImageOptions& options);

/// One rendered map: its values per pixel (NaN where no particle reaches), and the words
/// around it.
struct RenderedMap {
  View view;
  std::vector<double> values;
  FigureText text;
};

/// Check options against the snapshot and interpolate. InputError names `where` or the option.
RenderedMap render_map(const io::Snapshot& snapshot, const ImageOptions& options,
                       const std::string& where);

/// The view render_map would use (centre, axes, width) for these particles.
View choose_view(const Particles& particles, const ImageOptions& options);

/// The colour scale: options.range if given, else auto_scale over `values`.
ColourScale choose_scale(const std::vector<double>& values, const ImageOptions& options);

}  // namespace sph::render
