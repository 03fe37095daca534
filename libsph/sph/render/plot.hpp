#pragma once
// Line plots for the reports beside the tables (`analyze profile --plot`, `analyze
// conservation --plot`, `icgen body --relax --plot`): panels stacked over one shared x axis,
// each with its own y axis (linear or logarithmic), series as lines and/or markers in the
// Okabe & Ito (2008) colour-blind-safe palette, a legend per panel, horizontal reference bands.
// Drawn on canvas.hpp, so no display is needed.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sph/render/canvas.hpp"

namespace sph::render {

struct Series {
  std::string label;
  std::vector<double> x, y;  ///< non-finite points are gaps (and left out on log axes if <= 0)
  bool line = true;
  bool markers = false;
  int colour = -1;  ///< index into the palette; -1 = the series' position in its panel
};

struct Panel {
  std::string y_label;  ///< with its unit, markup as canvas.hpp
  bool log_y = false;
  std::vector<Series> series;
  /// Shaded horizontal band, e.g. the +-1% a criterion allows.
  std::optional<std::pair<double, double>> band;
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  bool log_x = false;
  std::vector<Panel> panels;
  int width = 900;
  int panel_height = 260;
};

/// The palette's colour k (cycled).
Rgb palette(int k);

Canvas draw_plot(const PlotSpec& spec);

/// Write a plot as PNG atomically ("-": standard output).
void write_plot(const PlotSpec& spec, const std::string& path);

}  // namespace sph::render
