#pragma once
// --write-ids of clumps, remnants and disk: the input snapshot again, with one integer field
// per particle added (e.g. to colour it in ParaView after `analyze vtk`).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "sph/io/snapshot.hpp"

namespace analyze_cli {

inline void write_with_ids(const std::string& path, sph::io::Snapshot& snap, sph::Field field,
                           const std::vector<std::int64_t>& values) {
  snap.particles.require(field);
  auto ids = snap.particles.integer(field);
  std::copy(values.begin(), values.end(), ids.begin());
  sph::io::write_snapshot(path, snap, {field});
}

}  // namespace analyze_cli
