#include "image_options.hpp"

#include <cmath>

#include "sph/app/program.hpp"
#include "sph/core/error.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/render/colour_map.hpp"

namespace analyze {

namespace {
double number(const std::string& text, const std::string& option, const std::string& whole) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw sph::InputError(option, "bad value '" + whole + "'");
  return v;
}
}  // namespace

void add_image_options(CLI::App& cmd, ImageArguments& a) {
  cmd.add_option("--field", a.field,
                 "SWIFT dataset to show (vectors: |v|); default: surface density in a "
                 "projection, Densities in a cross-section");
  cmd.add_option("--projection", a.projection, "image plane (right, up) of a projection")
      ->check(CLI::IsMember({"xy", "xz", "yz"}))
      ->capture_default_str();
  cmd.add_option("--normal", a.normal,
                 "X,Y,Z: line of sight towards the viewer, any direction (instead of "
                 "--projection)")
      ->delimiter(',')
      ->expected(3);
  cmd.add_option("--slice", a.slice,
                 "cross-section through a plane: x=V, y=V, z=V (m), or V along --normal; "
                 "'centre' = through the picture's centre")
      ->expected(1);
  cmd.add_flag("--normalise", a.normalise,
               "cross-section of a field: divide by sum (m/rho) W (smooth at free surfaces)");
  cmd.add_option("--centre", a.centre, "X,Y,Z: the picture's centre in m (default: centre of mass)")
      ->delimiter(',')
      ->expected(3);
  cmd.add_option("--width", a.width,
                 "metres across the picture (default: 99% of the particles, plus 10%)")
      ->check(sph::app::positive_number());
  cmd.add_option("--pixels", a.pixels, "N (square) or NXxNY")->capture_default_str();
  auto* log = cmd.add_flag("--log", a.log, "logarithmic colour scale");
  auto* linear = cmd.add_flag("--linear", a.linear,
                              "linear colour scale (default: logarithmic for positive fields "
                              "spanning more than a factor 100)");
  log->excludes(linear);
  cmd.add_option("--range", a.range, "MIN:MAX of the colour scale, in the field's SI unit");
  cmd.add_option("--colour-map", a.colour_map,
                 "perceptually uniform map: " + sph::render::colour_map_names())
      ->capture_default_str();
  cmd.add_option("--kernel", a.kernel,
                 "interpolation kernel (default: the run's hydro:kernel, else wendland_c2)");
}

sph::render::ImageOptions image_options(const ImageArguments& a) {
  sph::render::ImageOptions o;
  o.field = a.field;
  o.projection = a.projection;
  if (!a.normal.empty()) o.normal = sph::render::Vec3{a.normal[0], a.normal[1], a.normal[2]};
  if (!a.centre.empty()) o.centre = sph::render::Vec3{a.centre[0], a.centre[1], a.centre[2]};
  if (a.slice && *a.slice != "centre") o.slice = *a.slice;
  if (a.slice && *a.slice == "centre") o.slice = "";
  o.normalise = a.normalise;
  o.width = a.width;
  const auto x = a.pixels.find('x');
  const double px = number(a.pixels.substr(0, x), "--pixels", a.pixels);
  const double py =
      x == std::string::npos ? 0.0 : number(a.pixels.substr(x + 1), "--pixels", a.pixels);
  if (px < 16 || px > 16384 || (x != std::string::npos && (py < 16 || py > 16384)) ||
      px != std::floor(px) || py != std::floor(py))
    throw sph::InputError(
        "--pixels", "expected N or NXxNY with whole numbers in 16..16384, got '" + a.pixels + "'");
  o.pixels_x = static_cast<int>(px);
  o.pixels_y = static_cast<int>(py);
  if (a.log) o.log = true;
  if (a.linear) o.log = false;
  if (!a.range.empty()) {
    const auto colon = a.range.find(':', a.range[0] == '-' ? 1 : 0);
    if (colon == std::string::npos)
      throw sph::InputError("--range", "expected MIN:MAX, got '" + a.range + "'");
    o.range = {number(a.range.substr(0, colon), "--range", a.range),
               number(a.range.substr(colon + 1), "--range", a.range)};
  }
  o.colour_map = sph::render::parse_colour_map(a.colour_map);
  if (!a.kernel.empty()) o.kernel = sph::kernels::parse_kernel_type(a.kernel);
  return o;
}

}  // namespace analyze
