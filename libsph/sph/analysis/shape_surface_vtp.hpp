#pragma once
// `analyze remnants --surface FILE.vtp`: every remnant's alpha-shape boundary
// (remnant_shape.hpp) as one VTK XML PolyData file for ParaView: triangles oriented outward,
// points in m, a cell array `RemnantID` (1 = the most massive). Base64-encoded, zlib-compressed
// inline data, so that the file is well-formed XML. Written atomically (io::AtomicOutput), as
// the .vtu files are.
#include <cstdint>
#include <string>
#include <vector>

#include "sph/analysis/remnant_shape.hpp"

namespace sph::analysis {

/// surfaces[k] is the boundary of the remnant with ID ids[k]. Throws InputError naming `path`
/// if it cannot be written.
void write_surface_vtp(const std::string& path, const std::vector<ShapeSurface>& surfaces,
                       const std::vector<std::int64_t>& ids);

}  // namespace sph::analysis
