// The plot layer draws what it is given where the axes say (issue 24, "plots beside tables"):
// a series' points land on the pixels its axes map them to, log axes map decades evenly, the
// criterion band is shaded, non-finite points leave gaps; and the figure text helpers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sph/core/error.hpp"
#include "sph/io/numeric_table.hpp"
#include "sph/render/canvas.hpp"
#include "sph/render/figure.hpp"
#include "sph/render/plot.hpp"

namespace {

using namespace sph::render;

/// Pixels of colour c in the canvas (exact match).
int count(const Canvas& c, Rgb colour) {
  int n = 0;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) n += c.pixel(x, y) == colour;
  return n;
}

TEST(RenderPlot, MarkersLandWhereTheAxesPutThem) {
  // Two markers at the data range's ends; the range is widened by 4% on each side, so their
  // centres are 1/1.08 of the frame apart, symmetric about its middle: found by colour.
  PlotSpec spec;
  spec.width = 600;
  spec.panel_height = 300;
  Panel p;
  Series s;
  s.x = {0.0, 10.0};
  s.y = {0.0, 5.0};
  s.line = false;
  s.markers = true;
  s.colour = 1;
  p.series.push_back(s);
  spec.panels.push_back(p);
  const Canvas c = draw_plot(spec);
  const Rgb col = palette(1);
  int n = 0, xmin = 1 << 20, xmax = -1;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x)
      if (c.pixel(x, y) == col) {
        ++n;
        xmin = std::min(xmin, x);
        xmax = std::max(xmax, x);
      }
  ASSERT_GT(n, 4);
  // The markers' centres are symmetric about the frame's centre (equal 4% padding).
  const int font = 600 / 60, left = font * 6, right = font * 2;
  EXPECT_NEAR(0.5 * (xmin + xmax), 0.5 * (left + (600 - right)), 1.5);
  const double frame_w = (600 - right) - left;
  EXPECT_NEAR(xmax - xmin, frame_w / 1.08, 6.0);  // marker diameters widen the span
}

TEST(RenderPlot, LogAxisAndGapsAndBand) {
  PlotSpec spec;
  Panel p;
  p.log_y = true;
  p.band = std::pair{1e-3, 1e-2};
  Series s;
  s.x = {0, 1, 2, 3, 4};
  s.y = {1e-4, 1e-3, std::numeric_limits<double>::quiet_NaN(), 1e-1, -1.0};  // gap, and <= 0
  s.colour = 2;
  p.series.push_back(s);
  spec.panels.push_back(p);
  const Canvas c = draw_plot(spec);
  EXPECT_GT(count(c, Rgb{232, 232, 232}), 1000);  // the band is shaded
  EXPECT_GT(count(c, palette(2)), 20);            // the segment from 0 to 1 is drawn
}

TEST(RenderFigure, TicksAndLabels) {
  EXPECT_EQ(nice_ticks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  EXPECT_EQ(tick_label(0), "0");
  EXPECT_EQ(tick_label(2000), "2000");
  EXPECT_EQ(tick_label(0.05), "0.05");
  EXPECT_EQ(tick_label(1e20), "10^{20}");
  EXPECT_EQ(tick_label(3e9), "3x10^{9}");
  EXPECT_EQ(time_label(12.5), "t = 12.5 s");
  EXPECT_EQ(time_label(7200), "t = 2 h");
  EXPECT_EQ(time_label(3 * 86400), "t = 3 d");
  // A log scale over positive values spanning > 100; zeros (empty pixels) do not prevent it.
  const auto s = auto_scale({0.0, 1.0, 10.0, 1000.0}, std::nullopt, ColourMapName::magma);
  EXPECT_TRUE(s.log);
  EXPECT_EQ(s.max, 1000.0);
  EXPECT_FALSE(auto_scale({-1.0, 1.0, 1000.0}, std::nullopt, ColourMapName::viridis).log);
}

TEST(RenderFigure, SizeDoesNotDependOnTheTime) {
  // A movie's frames differ in their time label only: the layout (one title line or two) must
  // not follow its width, or frames change size. Every width from 200 to 700 pixels.
  for (int nx = 200; nx <= 700; nx += 3) {
    const std::vector<double> values(static_cast<std::size_t>(nx) * 50, 1.0);
    FigureText text{"Surface density", "kg m^{-2}",
                    "projected along (-0.577, -0.577, -0.577), wendland_c2", 0.0, 1e7};
    const ColourScale scale;
    const Canvas a = compose_figure(values, nx, 50, scale, text);
    text.time = 3.3e5;  // "t = 3.82 d" against "t = 0 s"
    const Canvas b = compose_figure(values, nx, 50, scale, text);
    ASSERT_EQ(a.height(), b.height()) << nx << " pixels";
  }
}

TEST(RenderCanvas, TextDrawsInkAndSuperscriptsAreSmaller) {
  Canvas c(200, 60);
  const int w = c.text(5, 40, "10^{20}", 20, Rgb{0, 0, 0});
  EXPECT_GT(w, Canvas::text_width("10", 20));
  EXPECT_LT(w, Canvas::text_width("1020", 20));  // the exponent is set smaller
  int ink = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 200; ++x) ink += c.pixel(x, y).r < 128;
  EXPECT_GT(ink, 50);
}

TEST(NumericTable, ParsesAndNamesBadCells) {
  const auto t = sph::io::parse_numeric_table("a,b\n1,nan\n2,3\n", ',', "t.csv");
  EXPECT_EQ(t.values("a"), (std::vector<double>{1, 2}));
  EXPECT_TRUE(std::isnan(t.values("b")[0]));
  try {
    sph::io::parse_numeric_table("a,b\n1,x\n", ',', "t.csv");
    FAIL();
  } catch (const sph::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv: line 2, column b: not a number ('x')"),
              std::string::npos);
  }
  EXPECT_THROW(t.values("c"), sph::InputError);
}

}  // namespace
