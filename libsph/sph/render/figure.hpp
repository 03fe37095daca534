#pragma once
// A rendered map as a figure for a paper: the map, a colour bar with its quantity, unit and
// ticks (linear, or decades when logarithmic), a length scale bar in km, the snapshot's time
// and a line saying what the picture shows. Pure layout over canvas.hpp.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sph/render/canvas.hpp"
#include "sph/render/colour_map.hpp"

namespace sph::render {

/// What the colour scale spans and how.
struct ColourScale {
  double min = 0, max = 1;
  bool log = false;
  ColourMapName map = ColourMapName::viridis;
  /// t in [0, 1] of a value (clamped; values <= 0 on a log scale map to 0).
  double position(double value) const;
};

/// Choose a scale from the pixels' values (NaN = empty): `log` unset = logarithmic when no
/// value is negative and the positive ones span more than a factor 100; the range is the values'
/// from the 0.1st percentile (log: but no lower than 1e-6 of the maximum) to the maximum.
ColourScale auto_scale(const std::vector<double>& values, std::optional<bool> log,
                       ColourMapName map);

struct FigureText {
  std::string quantity;  ///< e.g. "Surface density"
  std::string unit;      ///< e.g. "kg m^{-2}" (markup as canvas.hpp)
  std::string caption;   ///< e.g. "projection along z"
  double time = 0;       ///< s
  double width = 1;      ///< metres across the map
};

/// Lay out the figure around `values` (pixels_x * pixels_y, row-major from the bottom row).
Canvas compose_figure(const std::vector<double>& values, int pixels_x, int pixels_y,
                      const ColourScale& scale, const FigureText& text);

/// "t = 2.78 h" and the like: seconds below 100 s, hours below two days, days beyond.
std::string time_label(double seconds);
/// Ticks of a linear axis: about `target` round values (1, 2, 5 x 10^k) within [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 5);
/// Labelled ticks of an axis over [lo, hi], as (value, label): on a log axis the decades
/// "10^{k}" (every stride-th, at most target + 1), or when fewer than two fall inside, round
/// values, or at least its two ends; on a linear axis nice_ticks(lo, hi, target). The colour
/// bar and the plots share it.
std::vector<std::pair<double, std::string>> labelled_ticks(double lo, double hi, bool log,
                                                           int target);
/// A tick label: "0", "2.5", "1500", "3x10^{9}" (markup) as short as exact.
std::string tick_label(double value);

}  // namespace sph::render
