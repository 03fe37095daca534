#pragma once
// Perceptually uniform colour maps for SPH renderings: equal steps in the data give equal steps
// in perceived lightness, so that a picture shows the field and not the map (viridis family,
// van der Walt & Smith 2015; cividis, Nunez et al. 2018, also for colour-vision deficiency).
#include <array>
#include <string>
#include <string_view>

namespace sph::render {

enum class ColourMapName { viridis, magma, inferno, plasma, cividis };

/// An 8-bit sRGB colour.
struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

class ColourMap {
 public:
  explicit ColourMap(ColourMapName name = ColourMapName::viridis);
  /// The colour at t in [0, 1] (clamped), linear between the map's 256 samples.
  Rgb operator()(double t) const;
  ColourMapName name() const { return name_; }

 private:
  ColourMapName name_;
  const std::array<std::array<double, 3>, 256>* table_;
};

/// "viridis", "magma", "inferno", "plasma", "cividis".
std::string_view colour_map_name(ColourMapName name);
/// Inverse of colour_map_name; InputError(option, ...) naming the value and the choices.
ColourMapName parse_colour_map(std::string_view name, const std::string& option = "--colour-map");
/// The names, comma separated.
std::string colour_map_names();

}  // namespace sph::render
