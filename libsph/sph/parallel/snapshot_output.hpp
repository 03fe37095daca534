#pragma once
// Snapshots of a run over many processes (issue 22): one file in SWIFT's layout, each rank
// writing its particles' rows, and its pool entries, at their place in the global (key, ID)
// order through HDF5's MPI-IO driver, so that no rank holds more than its share and the file
// is the serial run's byte for byte. The file is written under a temporary name that rank 0
// renames over the target when every rank has written. A build whose HDF5 has no MPI-IO, or a
// write to standard output, gathers the particles on rank 0, which writes them.
#include <cstdint>
#include <string>
#include <vector>

#include "sph/io/snapshot.hpp"
#include "sph/parallel/communicator.hpp"

namespace sph::parallel {

/// Write the ranks' particles (`local.particles`, in rank order) as one snapshot at `path`,
/// with `local`'s header and parameters (the same on every rank). Datasets go in pieces of
/// at most `piece_bytes` per rank and call. Collective; a failure on any rank is thrown on
/// all (parallel::agreed) and leaves an existing `path` as it was. One process: the serial
/// io::write_snapshot.
void write_snapshot(const std::string& path, const io::Snapshot& local, const Communicator& comm,
                    const std::vector<Field>& extra_fields = {},
                    const std::vector<Field>& excluded_fields = {},
                    std::uint64_t piece_bytes = io::default_piece_bytes);

}  // namespace sph::parallel
