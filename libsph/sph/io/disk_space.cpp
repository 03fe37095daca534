#include "sph/io/disk_space.hpp"

#include <sys/statvfs.h>

#include <cstdio>
#include <fstream>

#include "sph/core/error.hpp"

namespace sph::io {

namespace {
std::string megabytes(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g MB", bytes / 1e6);
  return b;
}
}  // namespace

void require_space(const std::string& path, std::uint64_t bytes, const std::string& target,
                   const std::string& subject) {
  struct statvfs fs {};
  if (::statvfs(path.c_str(), &fs) == 0) {
    const double free_bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
    if (static_cast<double>(bytes) > free_bytes)
      throw InputError(target, "no space left on the device: " + subject + " needs about " +
                                   megabytes(static_cast<double>(bytes)) + ", " +
                                   megabytes(free_bytes) + " free");
  }
}

void require_tail(const std::string& path, std::string_view tail, const std::string& target) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const auto size = static_cast<std::streamoff>(in.tellg());
  const std::streamoff want = static_cast<std::streamoff>(tail.size()) + 64;
  std::string end;
  if (in && size > 0) {
    const std::streamoff from = size > want ? size - want : 0;
    in.seekg(from);
    end.resize(static_cast<std::size_t>(size - from));
    in.read(end.data(), static_cast<std::streamsize>(end.size()));
  }
  while (!end.empty() && (end.back() == '\n' || end.back() == ' ' || end.back() == '\r'))
    end.pop_back();
  if (end.size() < tail.size() || end.compare(end.size() - tail.size(), tail.size(), tail) != 0)
    throw InputError(target, "the written file is incomplete (" + std::to_string(size) +
                                 " bytes, no closing " + std::string(tail) +
                                 "): the disk may be full; the earlier file is kept");
}

}  // namespace sph::io
