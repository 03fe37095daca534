#include "sph/render/colour_map.hpp"

#include <algorithm>
#include <cmath>

#include "sph/core/error.hpp"
#include "sph/render/colour_map_tables.hpp"

namespace sph::render {

namespace {
constexpr std::array<ColourMapName, 5> all_maps{ColourMapName::viridis, ColourMapName::magma,
                                                ColourMapName::inferno, ColourMapName::plasma,
                                                ColourMapName::cividis};

const detail::ColourTable& table_of(ColourMapName name) {
  switch (name) {
    case ColourMapName::magma:
      return detail::magma_table;
    case ColourMapName::inferno:
      return detail::inferno_table;
    case ColourMapName::plasma:
      return detail::plasma_table;
    case ColourMapName::cividis:
      return detail::cividis_table;
    case ColourMapName::viridis:
      break;
  }
  return detail::viridis_table;
}

unsigned char to_byte(double c) {
  return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}
}  // namespace

ColourMap::ColourMap(ColourMapName name) : name_(name), table_(&table_of(name)) {}

Rgb ColourMap::operator()(double t) const {
  if (!(t >= 0)) t = 0;  // NaN too
  const double x = std::min(t, 1.0) * 255.0;
  const auto k = std::min(static_cast<std::size_t>(x), std::size_t{254});
  const double f = x - static_cast<double>(k);
  const auto& a = (*table_)[k];
  const auto& b = (*table_)[k + 1];
  return {to_byte(a[0] + f * (b[0] - a[0])), to_byte(a[1] + f * (b[1] - a[1])),
          to_byte(a[2] + f * (b[2] - a[2]))};
}

std::string_view colour_map_name(ColourMapName name) {
  switch (name) {
    case ColourMapName::magma:
      return "magma";
    case ColourMapName::inferno:
      return "inferno";
    case ColourMapName::plasma:
      return "plasma";
    case ColourMapName::cividis:
      return "cividis";
    case ColourMapName::viridis:
      break;
  }
  return "viridis";
}

std::string colour_map_names() {
  std::string s;
  for (const auto m : all_maps) s += (s.empty() ? "" : ", ") + std::string(colour_map_name(m));
  return s;
}

ColourMapName parse_colour_map(std::string_view name, const std::string& option) {
  for (const auto m : all_maps)
    if (colour_map_name(m) == name) return m;
  throw InputError(option, "unknown colour map '" + std::string(name) + "' (choose one of " +
                               colour_map_names() + ")");
}

}  // namespace sph::render
