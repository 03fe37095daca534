#pragma once
// The rendering options `analyze image` and `analyze movie` share, as command-line text and
// parsed into sph::render::ImageOptions.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sph/render/sph_image.hpp"

namespace analyze {

struct ImageArguments {
  std::string field, projection = "xy", colour_map = "viridis", kernel;
  std::vector<double> normal, centre;
  std::optional<std::string> slice;
  bool normalise = false, log = false, linear = false;
  std::optional<double> width;
  std::string pixels = "800", range;
};

void add_image_options(CLI::App& cmd, ImageArguments& a);

/// Parse; InputError naming the option and the value.
sph::render::ImageOptions image_options(const ImageArguments& a);

}  // namespace analyze
