#include "sph/render/canvas.hpp"

#include <vtkFreeTypeTools.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkStdString.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/streams.hpp"

namespace sph::render {

namespace {

/// A run of text at one size: the body text, a superscript (+1) or a subscript (-1).
struct Segment {
  std::string text;
  int shift = 0;
  bool small() const { return shift != 0; }
};

std::vector<Segment> parse_markup(std::string_view s) {
  std::vector<Segment> out;
  std::string plain;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if ((s[i] == '^' || s[i] == '_') && i + 1 < s.size() && s[i + 1] == '{') {
      const auto close = s.find('}', i + 2);
      if (close != std::string_view::npos) {
        if (!plain.empty()) out.push_back({plain, 0});
        plain.clear();
        out.push_back({std::string(s.substr(i + 2, close - i - 2)), s[i] == '^' ? 1 : -1});
        i = close;
        continue;
      }
    }
    plain += s[i];
  }
  if (!plain.empty()) out.push_back({plain, 0});
  return out;
}

int superscript_size(int size) {
  return std::max(6, static_cast<int>(std::lround(0.7 * size)));
}

/// The rendered run as coverage (alpha) rows from the bottom of its line box, whose bottom
/// row lies `descent` pixels below the baseline.
struct Glyphs {
  int width = 0, height = 0, descent = 0;
  std::vector<unsigned char> alpha;  // row 0 = bottom
};

Glyphs render_run(const std::string& text, int size) {
  Glyphs g;
  if (text.empty()) return g;
  vtkNew<vtkTextProperty> property;
  property->SetFontFamilyToArial();
  property->SetFontSize(size);
  property->SetColor(1, 1, 1);
  property->SetJustificationToLeft();
  property->SetVerticalJustificationToBottom();
  auto* tools = vtkFreeTypeTools::GetInstance();
  vtkTextRenderer::Metrics metrics;
  vtkNew<vtkImageData> image;
  int dims[2] = {0, 0};
  if (!tools->GetMetrics(property, vtkStdString(text), 72, metrics) ||
      !tools->RenderString(property, vtkStdString(text), 72, image, dims))
    throw std::runtime_error("FreeType could not render the text '" + text + "'");
  int extent[6];
  image->GetExtent(extent);
  g.width = std::min(dims[0], extent[1] - extent[0] + 1);
  g.height = std::min(dims[1], extent[3] - extent[2] + 1);
  g.descent = -metrics.Descent[1] + 1;
  g.alpha.resize(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
  const int components = image->GetNumberOfScalarComponents();
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const auto* p = static_cast<const unsigned char*>(
          image->GetScalarPointer(extent[0] + x, extent[2] + y, 0));
      g.alpha[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) +
              static_cast<std::size_t>(x)] = components == 4 ? p[3] : p[0];
    }
  return g;
}

int run_width(const Segment& s, int size) {
  if (s.text.empty()) return 0;
  vtkNew<vtkTextProperty> property;
  property->SetFontFamilyToArial();
  property->SetFontSize(s.small() ? superscript_size(size) : size);
  int bbox[4] = {0, 0, 0, 0};
  vtkFreeTypeTools::GetInstance()->GetBoundingBox(property, vtkStdString(s.text), 72, bbox);
  return bbox[1] - bbox[0] + 1;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width),
      height_(height),
      pixels_(static_cast<std::size_t>(std::max(width, 0)) *
                  static_cast<std::size_t>(std::max(height, 0)),
              background) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("Canvas: empty picture");
}

void Canvas::set_pixel(int x, int y, Rgb c) {
  if (x >= 0 && y >= 0 && x < width_ && y < height_) pixels_[index(x, y)] = c;
}

void Canvas::blend(int x, int y, Rgb c, double alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || !(alpha > 0)) return;
  alpha = std::min(alpha, 1.0);
  auto& p = pixels_[index(x, y)];
  auto mix = [alpha](unsigned char a, unsigned char b) {
    return static_cast<unsigned char>(std::lround(a + alpha * (b - a)));
  };
  p = {mix(p.r, c.r), mix(p.g, c.g), mix(p.b, c.b)};
}

void Canvas::fill_box(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(y0, 0); y < std::min(y1, height_); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, width_); ++x) pixels_[index(x, y)] = c;
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, double line_width) {
  // Coverage of each pixel centre by the stroke: 1 within half a width of the segment,
  // falling linearly to 0 over the next pixel (a one-pixel antialiasing ramp).
  const double half = 0.5 * line_width;
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  const int xa = static_cast<int>(std::floor(std::min(x0, x1) - half - 1));
  const int xb = static_cast<int>(std::ceil(std::max(x0, x1) + half + 1));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1) - half - 1));
  const int yb = static_cast<int>(std::ceil(std::max(y0, y1) + half + 1));
  for (int y = std::max(ya, 0); y <= std::min(yb, height_ - 1); ++y)
    for (int x = std::max(xa, 0); x <= std::min(xb, width_ - 1); ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(px - t * dx, py - t * dy);
      const double coverage = std::clamp(half + 0.5 - d, 0.0, 1.0);
      blend(x, y, c, coverage);
    }
}

int Canvas::text_width(std::string_view text, int size) {
  int w = 0;
  for (const auto& s : parse_markup(text)) w += run_width(s, size);
  return w;
}

int Canvas::text(int x, int y, std::string_view text, int size, Rgb c, Anchor anchor) {
  const int total = text_width(text, size);
  if (anchor == Anchor::centre) x -= total / 2;
  if (anchor == Anchor::right) x -= total;
  int pen = x;
  for (const auto& s : parse_markup(text)) {
    const int run_size = s.small() ? superscript_size(size) : size;
    const auto g = render_run(s.text, run_size);
    // A superscript's baseline sits 0.45 of the body size above the body's, a subscript's 0.2
    // below.
    const int baseline = s.shift > 0   ? y - static_cast<int>(std::lround(0.45 * size))
                         : s.shift < 0 ? y + static_cast<int>(std::lround(0.2 * size))
                                       : y;
    for (int row = 0; row < g.height; ++row)
      for (int col = 0; col < g.width; ++col) {
        const auto a = g.alpha[static_cast<std::size_t>(row) * static_cast<std::size_t>(g.width) +
                               static_cast<std::size_t>(col)];
        if (a != 0) blend(pen + col, baseline + g.descent - row, c, a / 255.0);
      }
    pen += run_width(s, size);
  }
  return pen - x;
}

std::string Canvas::png() const {
  vtkNew<vtkImageData> image;
  image->SetDimensions(width_, height_, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* rgb = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < height_; ++y)  // VTK's rows start at the bottom
    for (int x = 0; x < width_; ++x) {
      const Rgb p = pixels_[index(x, height_ - 1 - y)];
      unsigned char* q = rgb + 3 * index(x, y);
      q[0] = p.r;
      q[1] = p.g;
      q[2] = p.b;
    }
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (writer->GetErrorCode() != 0 || bytes == nullptr)
    throw std::runtime_error("VTK could not encode the PNG");
  return {reinterpret_cast<const char*>(bytes->GetPointer(0)),
          static_cast<std::size_t>(bytes->GetNumberOfTuples() * bytes->GetNumberOfComponents())};
}

void Canvas::write_png(const std::string& path) const {
  const std::string bytes = png();
  if (io::is_stream(path))
    io::write_standard_output(bytes);
  else
    io::write_file_atomically(path, bytes);
}

}  // namespace sph::render
