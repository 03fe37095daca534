#include "sph/io/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>

#include "sph/core/error.hpp"

namespace sph::io {

namespace fs = std::filesystem;

namespace {
constexpr const char* lock_name = ".sphrun.lock";

bool is_run_file(const std::string& name) {
  static const std::regex snapshot(R"(snapshot_[0-9]+\.(h5|hdf5))");
  return name == "diagnostics.tsv" || name == "checkpoint.h5" || std::regex_match(name, snapshot);
}
}  // namespace

std::vector<std::string> run_files(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return names;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (is_run_file(name)) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

RunFolderLock::RunFolderLock(const std::string& folder)
    : path_((fs::path(folder) / lock_name).string()) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(folder,
                     std::string("cannot create the run's lock file: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const auto got = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    std::string holder = got > 0 ? std::string(pid, static_cast<std::size_t>(got)) : "";
    holder.erase(
        std::find_if(holder.begin(), holder.end(), [](char c) { return c < '0' || c > '9'; }),
        holder.end());
    throw InputError(folder, std::string("another run is writing this folder") +
                                 (holder.empty() ? "" : " (process " + holder + ")") +
                                 "; wait for it to end or choose another folder");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const auto wrote = ::pwrite(fd_, me.data(), me.size(), 0);
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding it: no one can take a lock on a removed file
  ::close(fd_);
}

void prepare_new_run_folder(const std::string& folder, bool overwrite) {
  const auto names = run_files(folder);
  if (names.empty()) return;
  if (!overwrite) {
    std::string list;
    for (std::size_t k = 0; k < std::min<std::size_t>(names.size(), 3); ++k)
      list += (k ? ", " : "") + names[k];
    if (names.size() > 3) list += ", ... (" + std::to_string(names.size()) + " files)";
    throw InputError(folder, "holds another run's files (" + list +
                                 "): choose another folder, resume it with --resume, or give "
                                 "--overwrite to remove them first");
  }
  for (const auto& name : names) {
    std::error_code ec;
    fs::remove(fs::path(folder) / name, ec);
    if (ec)
      throw InputError((fs::path(folder) / name).string(),
                       "cannot be removed for --overwrite: " + ec.message());
  }
}

}  // namespace sph::io
