#pragma once
// A run's output folder (issue 25, item 3): a new run never mixes with another run's files,
// and two runs never write one folder at once.
//   - run files are snapshot_NNNN.h5/.hdf5, diagnostics.tsv and checkpoint.h5 (PRODUCT.md,
//     "Scenes"); other files (an IC, a user's notes) are not the run's and are left alone;
//   - a new run refuses a folder that holds run files unless told to overwrite, and then
//     removes them first (not after: no old snapshot can outlive the new run's start);
//   - while a run writes, it holds an advisory lock (flock) on `.sphrun.lock` in the folder;
//     the kernel releases it when the process ends, even by kill -9, so a stale lock file
//     never blocks a later run.
#include <string>
#include <vector>

namespace sph::io {

/// The run files in `folder`, sorted by name (empty if the folder does not exist).
std::vector<std::string> run_files(const std::string& folder);

/// Hold the folder's lock for this object's life. InputError naming the folder (and the
/// holder's process ID when known) if another process holds it.
class RunFolderLock {
 public:
  explicit RunFolderLock(const std::string& folder);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

/// For a new run: create `folder`; if it holds run files, InputError listing some of them
/// unless `overwrite`, which removes them. Call while holding the folder's lock.
void prepare_new_run_folder(const std::string& folder, bool overwrite);

}  // namespace sph::io
