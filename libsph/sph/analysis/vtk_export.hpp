#pragma once
// ParaView export through VTK's XML writers (PRODUCT.md "Files: Visualisation"): one
// UnstructuredGrid file (.vtu) per snapshot, one VTK_VERTEX cell per particle so that every
// representation (Points, Point Gaussian) renders it, positions as points and every allocated
// field as point data under its SWIFT dataset name (vectors as 3-component arrays, integer
// fields such as MaterialIDs, ClumpIDs, RemnantIDs as 64-bit integers). Binary appended data,
// zlib-compressed. A .pvd collection lists the files with their times (Header Time) so that
// ParaView opens the run as a time series.
#include <string>
#include <vector>

#include "sph/io/snapshot.hpp"

namespace sph::analysis {

/// Write one snapshot as a .vtu file, atomically (temporary file, then rename).
void write_vtu(const io::Snapshot& snapshot, const std::string& path);

struct PvdEntry {
  double time = 0.0;
  std::string file;  ///< relative to the .pvd's folder
};

/// Write a ParaView collection (.pvd), atomically.
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

/// `analyze vtk`: each snapshot to `<pvd stem>_NNNN.vtu` beside `pvd_path`, then the .pvd.
/// All of them are written into a staging folder beside the target and moved into place only
/// when every one is complete, so a failure part-way leaves an earlier export as it was.
/// Returns the entries written.
std::vector<PvdEntry> export_run(const std::vector<std::string>& snapshot_files,
                                 const std::string& pvd_path);

}  // namespace sph::analysis
