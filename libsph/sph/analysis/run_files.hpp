#pragma once
// The snapshots of a run: a folder means every `snapshot_NNNN.h5` (or `.hdf5`) in it, in the
// order of NNNN (sphrun's naming, PRODUCT.md "Scenes"); files are taken as given.
#include <string>
#include <vector>

namespace sph::analysis {

/// Expand `inputs` (folders and snapshot files, in command-line order) into snapshot paths.
/// A folder without snapshot_NNNN files, or a path that does not exist, is an InputError
/// naming it.
std::vector<std::string> snapshot_paths(const std::vector<std::string>& inputs);

}  // namespace sph::analysis
