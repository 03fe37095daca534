#pragma once
// The colour maps' sample tables (data in colour_map_tables.cpp); use colour_map.hpp.
#include <array>

namespace sph::render::detail {

using ColourTable = std::array<std::array<double, 3>, 256>;

extern const ColourTable viridis_table, magma_table, inferno_table, plasma_table, cividis_table;

}  // namespace sph::render::detail
