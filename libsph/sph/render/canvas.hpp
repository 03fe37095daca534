#pragma once
// An RGB picture to draw figures on without a display: filled boxes, antialiased lines, and
// text through VTK's FreeType renderer (vtkFreeTypeTools draws into an image and needs no
// OpenGL or X server; Debian's VTK 9.1 renders scenes only through X11/GLX). Coordinates are
// pixels from the top-left corner, x right, y down. Text takes "^{...}" for superscripts
// ("kg m^{-3}", "10^{20}") and "_{...}" for subscripts ("E_{tot}"); the built-in font has
// Latin characters only.
#include <string>
#include <string_view>
#include <vector>

#include "sph/render/colour_map.hpp"

namespace sph::render {

enum class Anchor { left, centre, right };

class Canvas {
 public:
  Canvas(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }

  Rgb pixel(int x, int y) const { return pixels_[index(x, y)]; }
  void set_pixel(int x, int y, Rgb c);
  /// Mix `c` into the pixel with weight alpha in [0, 1] (outside the picture: ignored).
  void blend(int x, int y, Rgb c, double alpha);
  /// Fill x0 <= x < x1, y0 <= y < y1 (clipped).
  void fill_box(int x0, int y0, int x1, int y1, Rgb c);
  /// A line of the given width in pixels, antialiased by its covered fraction of each pixel.
  void line(double x0, double y0, double x1, double y1, Rgb c, double line_width = 1.0);
  /// Draw `text` with its baseline at y; `x` is its left end, centre or right end. Returns the
  /// width drawn. `size` is the font's pixel height.
  int text(int x, int y, std::string_view text, int size, Rgb c, Anchor anchor = Anchor::left);
  /// The width `text` would take.
  static int text_width(std::string_view text, int size);

  /// The picture as PNG bytes (vtkPNGWriter).
  std::string png() const;
  /// Write the PNG atomically ("-": standard output).
  void write_png(const std::string& path) const;

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  int width_, height_;
  std::vector<Rgb> pixels_;
};

}  // namespace sph::render
