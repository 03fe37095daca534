#include "sph/render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/render/figure.hpp"

namespace sph::render {

namespace {

constexpr Rgb black{0, 0, 0}, light{232, 232, 232};

/// The data range of one axis over the series (positive values only on a log axis), widened
/// by 4% on each side, or to a decade's neighbours when it is a single value.
std::pair<double, double> data_range(const std::vector<const std::vector<double>*>& columns,
                                     bool log, std::optional<std::pair<double, double>> band) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* c : columns)
    for (const double v : *c)
      if (std::isfinite(v) && (!log || v > 0)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (band) {
    lo = std::min(lo, band->first);
    hi = std::max(hi, band->second);
  }
  if (!(hi >= lo)) return log ? std::pair{1.0, 10.0} : std::pair{0.0, 1.0};
  if (log) {
    double l0 = std::log10(lo), l1 = std::log10(hi);
    if (l1 - l0 < 1e-9) {
      l0 -= 0.5;
      l1 += 0.5;
    }
    const double pad = 0.04 * (l1 - l0);
    return {std::pow(10.0, l0 - pad), std::pow(10.0, l1 + pad)};
  }
  if (hi - lo <= 1e-12 * std::max(std::abs(hi), std::abs(lo))) {
    const double d = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    return {lo - d, hi + d};
  }
  const double pad = 0.04 * (hi - lo);
  return {lo - pad, hi + pad};
}

/// An axis mapping data to pixels.
struct Axis {
  double lo, hi;
  bool log;
  double p0, p1;  ///< pixel positions of lo and hi
  double operator()(double v) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    return p0 + t * (p1 - p0);
  }
  std::vector<std::pair<double, std::string>> ticks() const {
    return labelled_ticks(lo, hi, log, 5);
  }
};

bool plottable(double x, double y, bool log_x, bool log_y) {
  return std::isfinite(x) && std::isfinite(y) && (!log_x || x > 0) && (!log_y || y > 0);
}

}  // namespace

Rgb palette(int k) {
  // Okabe & Ito (2008), "Color Universal Design": black first, then the seven colours.
  static constexpr Rgb colours[] = {{0, 114, 178}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                                    {230, 159, 0}, {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};
  return colours[static_cast<std::size_t>(k % 8)];
}

Canvas draw_plot(const PlotSpec& spec) {
  const int font = std::clamp(spec.width / 60, 11, 22);
  const int left = font * 6, right = font * 2, top = font * 4, gap = font * 3;
  const int bottom = font * 4;
  const int n = std::max<int>(1, static_cast<int>(spec.panels.size()));
  const int W = spec.width;
  const int H = top + n * spec.panel_height + (n - 1) * gap + bottom;
  Canvas c(W, H);
  c.text(left, font * 2, spec.title, font + 2, black);  // panels' labels start at 3.5 fonts

  std::vector<const std::vector<double>*> xs;
  for (const auto& p : spec.panels)
    for (const auto& s : p.series) xs.push_back(&s.x);
  const auto [xlo, xhi] = data_range(xs, spec.log_x, std::nullopt);
  const Axis xa{xlo, xhi, spec.log_x, static_cast<double>(left), static_cast<double>(W - right)};

  for (int k = 0; k < n && k < static_cast<int>(spec.panels.size()); ++k) {
    const Panel& panel = spec.panels[static_cast<std::size_t>(k)];
    const int y0 = top + k * (spec.panel_height + gap), y1 = y0 + spec.panel_height;
    std::vector<const std::vector<double>*> ys;
    for (const auto& s : panel.series) ys.push_back(&s.y);
    const auto [ylo, yhi] = data_range(ys, panel.log_y, panel.band);
    const Axis ya{ylo, yhi, panel.log_y, static_cast<double>(y1), static_cast<double>(y0)};
    if (panel.band) {
      const int b0 = static_cast<int>(std::lround(ya(panel.band->second)));
      const int b1 = static_cast<int>(std::lround(ya(panel.band->first)));
      c.fill_box(left, std::max(b0, y0), W - right, std::min(b1, y1), light);
    }
    // Frame, grid lines at the ticks, tick labels.
    for (const auto& [v, label] : ya.ticks()) {
      const double py = ya(v);
      if (py < y0 - 0.5 || py > y1 + 0.5) continue;
      c.line(left, py, W - right, py, Rgb{215, 215, 215});
      c.text(left - font / 2, static_cast<int>(py + font / 3.0), label, font, black, Anchor::right);
    }
    for (const auto& [v, label] : xa.ticks()) {
      const double px = xa(v);
      if (px < left - 0.5 || px > W - right + 0.5) continue;
      c.line(px, y0, px, y1, Rgb{215, 215, 215});
      if (k == n - 1)
        c.text(static_cast<int>(px), y1 + font + font / 2, label, font, black, Anchor::centre);
    }
    c.line(left, y0, W - right, y0, black);
    c.line(left, y1, W - right, y1, black);
    c.line(left, y0, left, y1, black);
    c.line(W - right, y0, W - right, y1, black);
    c.text(left, y0 - font / 2, panel.y_label, font, black);  // above its panel

    // Series, then the legend on a white box in the upper right.
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& ser = panel.series[s];
      const Rgb col = palette(ser.colour >= 0 ? ser.colour : static_cast<int>(s));
      const std::size_t m = std::min(ser.x.size(), ser.y.size());
      for (std::size_t i = 0; i < m; ++i) {
        if (!plottable(ser.x[i], ser.y[i], spec.log_x, panel.log_y)) continue;
        const double px = xa(ser.x[i]), py = std::clamp(ya(ser.y[i]), y0 - 1.0, y1 + 1.0);
        if (ser.markers) c.line(px, py, px, py, col, std::max(4.0, font / 2.5));  // a disc
        if (ser.line && i + 1 < m && plottable(ser.x[i + 1], ser.y[i + 1], spec.log_x, panel.log_y))
          c.line(px, py, xa(ser.x[i + 1]), std::clamp(ya(ser.y[i + 1]), y0 - 1.0, y1 + 1.0), col,
                 2.0);
      }
    }
    int legend_w = 0, entries = 0;
    for (const auto& ser : panel.series)
      if (!ser.label.empty()) {
        legend_w = std::max(legend_w, Canvas::text_width(ser.label, font));
        ++entries;
      }
    if (entries > 0) {
      const int line_h = font + font / 2;
      const int box_w = legend_w + 4 * font, box_h = entries * line_h + font / 2;
      // The corner that hides the fewest points: upper right, lower right, upper left, lower left.
      int bx0 = 0, by0 = 0, fewest = -1;
      for (int corner = 0; corner < 4; ++corner) {
        const int x0 = corner < 2 ? W - right - font / 2 - box_w : left + font / 2;
        const int yb = corner % 2 == 0 ? y0 + font / 2 : y1 - font / 2 - box_h;
        int hidden = 0;
        for (const auto& ser : panel.series)
          for (std::size_t i = 0; i < std::min(ser.x.size(), ser.y.size()); ++i) {
            if (!plottable(ser.x[i], ser.y[i], spec.log_x, panel.log_y)) continue;
            const double px = xa(ser.x[i]), py = ya(ser.y[i]);
            hidden += px >= x0 - font && px <= x0 + box_w + font && py >= yb - font &&
                      py <= yb + box_h + font;
          }
        if (fewest < 0 || hidden < fewest) {
          fewest = hidden;
          bx0 = x0;
          by0 = yb;
        }
      }
      const int bx1 = bx0 + box_w, by1 = by0 + box_h;
      c.fill_box(bx0, by0, bx1, by1, Rgb{255, 255, 255});
      c.line(bx0, by0, bx1, by0, Rgb{190, 190, 190});
      c.line(bx0, by1, bx1, by1, Rgb{190, 190, 190});
      c.line(bx0, by0, bx0, by1, Rgb{190, 190, 190});
      c.line(bx1, by0, bx1, by1, Rgb{190, 190, 190});
      int legend_y = by0 + font + font / 4;
      for (std::size_t s = 0; s < panel.series.size(); ++s) {
        const Series& ser = panel.series[s];
        if (ser.label.empty()) continue;
        const Rgb col = palette(ser.colour >= 0 ? ser.colour : static_cast<int>(s));
        const int lx = bx0 + 3 * font;
        c.text(lx, legend_y, ser.label, font, black);
        const double ly = legend_y - font / 3.0;
        if (ser.line) c.line(lx - 2.5 * font, ly, lx - font / 2.0, ly, col, 2.0);
        if (ser.markers)
          c.line(lx - 1.5 * font, ly, lx - 1.5 * font, ly, col, std::max(4.0, font / 2.5));
        legend_y += line_h;
      }
    }
  }
  c.text((left + W - right) / 2, H - font, spec.x_label, font, black, Anchor::centre);
  return c;
}

void write_plot(const PlotSpec& spec, const std::string& path) {
  draw_plot(spec).write_png(path);
}

}  // namespace sph::render
