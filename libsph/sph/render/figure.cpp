#include "sph/render/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sph::render {

namespace {
constexpr Rgb black{0, 0, 0}, white{255, 255, 255};

double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double f : {1.0, 2.0, 5.0, 10.0})
    if (f * decade >= raw) return f * decade;
  return 10 * decade;
}

/// The shortest fixed-point text that reads back as v (to 1e-9), e.g. "2000", "2.5", "0.05".
std::string trim_number(double v) {
  char buf[48];
  for (int decimals = 0; decimals <= 12; ++decimals) {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    if (std::abs(std::strtod(buf, nullptr) - v) <= 1e-9 * std::max(std::abs(v), 1e-300)) break;
  }
  return buf;
}
}  // namespace

double ColourScale::position(double value) const {
  if (!(value == value)) return 0.0;
  double t;
  if (log) {
    if (!(value > 0)) return 0.0;
    t = (std::log10(value) - std::log10(min)) / (std::log10(max) - std::log10(min));
  } else {
    t = (value - min) / (max - min);
  }
  return std::clamp(t, 0.0, 1.0);
}

ColourScale auto_scale(const std::vector<double>& values, std::optional<bool> log,
                       ColourMapName map) {
  std::vector<double> v;
  v.reserve(values.size());
  for (const double x : values)
    if (std::isfinite(x)) v.push_back(x);
  ColourScale s;
  s.map = map;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const double hi = v.back();
  // Zeros are empty pixels of a non-negative field (space around the bodies): the decision
  // looks at the positive values.
  const auto first_positive = std::upper_bound(v.begin(), v.end(), 0.0);
  const bool non_negative = v.front() >= 0 && first_positive != v.end();
  s.log = log.value_or(non_negative && hi > 100 * *first_positive);
  if (s.log) {
    std::vector<double> pos;
    for (const double x : v)
      if (x > 0) pos.push_back(x);
    if (pos.empty()) {
      s.log = false;
    } else {
      s.max = pos.back();
      s.min = std::max(pos[static_cast<std::size_t>(0.001 * static_cast<double>(pos.size() - 1))],
                       1e-6 * s.max);
      if (!(s.max > s.min)) s.max = s.min * 10;
      return s;
    }
  }
  s.min = v[static_cast<std::size_t>(0.001 * static_cast<double>(v.size() - 1))];
  s.max = hi;
  if (!(s.max > s.min)) s.max = s.min + (s.min == 0 ? 1 : std::abs(s.min) * 1e-6);
  return s;
}

std::string time_label(double t) {
  char buf[64];
  const double a = std::abs(t);
  if (a < 100)
    std::snprintf(buf, sizeof buf, "t = %.3g s", t);
  else if (a < 2 * 86400)
    std::snprintf(buf, sizeof buf, "t = %.3g h", t / 3600);
  else
    std::snprintf(buf, sizeof buf, "t = %.3g d", t / 86400);
  return buf;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double step = nice_step(hi - lo, target);
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1)
    ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
  return ticks;
}

std::vector<std::pair<double, std::string>> labelled_ticks(double lo, double hi, bool log,
                                                           int target) {
  std::vector<std::pair<double, std::string>> ticks;
  if (log) {
    const int first = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
    const int last = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    const int stride = std::max(1, (last - first + 1 + target) / (target + 1));
    for (int e = first; e <= last; ++e)
      if ((e - first) % stride == 0)
        ticks.emplace_back(std::pow(10.0, e), "10^{" + std::to_string(e) + "}");
    if (ticks.size() >= 2) return ticks;
    ticks.clear();  // less than two decades: round values on the log axis
  }
  for (const double v : nice_ticks(lo, hi, target))
    if (!log || v > 0) ticks.emplace_back(v, tick_label(v));
  if (log && ticks.size() < 2) {  // a very narrow range: label its ends
    ticks.clear();
    ticks.emplace_back(lo, tick_label(lo));
    ticks.emplace_back(hi, tick_label(hi));
  }
  return ticks;
}

std::string tick_label(double v) {
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e-2 && a < 1e5) return trim_number(v);
  const int e = static_cast<int>(std::floor(std::log10(a) + 1e-12));
  const double mantissa = v / std::pow(10.0, e);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", mantissa);
  const std::string m = buf;
  return (m == "1" ? "" : m == "-1" ? "-" : m + "x") + "10^{" + std::to_string(e) + "}";
}

Canvas compose_figure(const std::vector<double>& values, int nx, int ny, const ColourScale& scale,
                      const FigureText& text) {
  const int font = std::clamp(nx / 36, 11, 30);
  const int margin = std::max(font, nx / 40);
  // The caption goes beside the time, or below it when the picture is too narrow for both.
  const std::string time_text = time_label(text.time);
  // Decided by the caption and the widest time label of this form, not this one's time, so
  // that every frame of a movie has the same size.
  const bool two_lines =
      std::max(Canvas::text_width(time_text, font), Canvas::text_width("t = -8.88e+88 d", font)) +
          Canvas::text_width(text.caption, font) + font >
      nx;
  const int title_h = font * (two_lines ? 3 : 2) + (two_lines ? font / 3 : 0);
  const int bar_h = std::max(10, ny / 28);
  const int ticks_h = font * 2;
  const int label_h = font * 2;
  const int W = nx + 2 * margin;
  const int map_top = margin + title_h;
  const int bar_top = map_top + ny + font;
  const int H = bar_top + bar_h + ticks_h + label_h + margin / 2;
  Canvas c(W, H, white);
  const ColourMap cmap(scale.map);

  // The map (values' rows start at the bottom).
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double v = values[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) +
                              static_cast<std::size_t>(i)];
      c.set_pixel(margin + i, map_top + ny - 1 - j, cmap(scale.position(v)));
    }
  // Title line: time on the left, what is shown on the right.
  const int title_base = margin + font + font / 3;
  c.text(margin, title_base, time_text, font, black);
  if (two_lines)
    c.text(margin, title_base + font + font / 3, text.caption, font, black);
  else
    c.text(margin + nx, title_base, text.caption, font, black, Anchor::right);

  // Scale bar in km: a round length near a fifth of the width, bottom left inside the map.
  const double target = 0.2 * text.width;
  double len = nice_step(target, 1);
  if (len > 0.3 * text.width) len /= 2;
  const double bar_px = len / text.width * nx;
  const int sx = margin + margin, sy = map_top + ny - margin;
  const Rgb ink = white;  // every map here starts dark
  c.line(sx, sy, sx + bar_px, sy, ink, std::max(2.0, font / 6.0));
  c.line(sx, sy - font / 3.0, sx, sy + font / 3.0, ink, std::max(1.5, font / 8.0));
  c.line(sx + bar_px, sy - font / 3.0, sx + bar_px, sy + font / 3.0, ink,
         std::max(1.5, font / 8.0));
  const std::string length = len >= 1000 ? tick_label(len / 1000) + " km" : tick_label(len) + " m";
  c.text(static_cast<int>(sx + bar_px / 2), sy - font / 2, length, font, ink, Anchor::centre);

  // Colour bar with its frame, ticks and label.
  for (int i = 0; i < nx; ++i) {
    const Rgb col = cmap((i + 0.5) / nx);
    c.fill_box(margin + i, bar_top, margin + i + 1, bar_top + bar_h, col);
  }
  c.line(margin, bar_top, margin + nx, bar_top, black);
  c.line(margin, bar_top + bar_h, margin + nx, bar_top + bar_h, black);
  c.line(margin, bar_top, margin, bar_top + bar_h, black);
  c.line(margin + nx, bar_top, margin + nx, bar_top + bar_h, black);
  std::vector<std::pair<double, std::string>> ticks;  // (position 0..1, label)
  for (const auto& [v, label] : labelled_ticks(scale.min, scale.max, scale.log, scale.log ? 6 : 5))
    ticks.emplace_back(scale.position(v), label);
  int last_right = -1 << 30;  // labels that would touch the previous one are left out
  for (const auto& [t, label] : ticks) {
    const double x = margin + t * nx;
    const int w = Canvas::text_width(label, font);
    if (x - w / 2.0 < last_right + font / 2.0) continue;
    c.line(x, bar_top + bar_h, x, bar_top + bar_h + font / 2.0, black);
    c.text(static_cast<int>(std::lround(x)), bar_top + bar_h + font / 2 + font, label, font, black,
           Anchor::centre);
    last_right = static_cast<int>(x + w / 2.0);
  }
  const std::string label = text.quantity + (text.unit.empty() ? "" : " (" + text.unit + ")") +
                            (scale.log ? ", log scale" : "");
  c.text(margin + nx / 2, bar_top + bar_h + ticks_h + font + font / 4, label, font, black,
         Anchor::centre);
  return c;
}

}  // namespace sph::render
