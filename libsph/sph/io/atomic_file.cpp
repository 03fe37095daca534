#include "sph/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sph/core/error.hpp"

namespace sph::io {
namespace {

// Pending temporaries, kept in fixed storage so that the signal handler can read them
// without allocating (only async-signal-safe calls there: unlink, _exit).
constexpr std::size_t max_pending = 64;
constexpr std::size_t max_path = 4096;
std::array<std::array<char, max_path>, max_pending> pending_paths{};
std::array<std::atomic<bool>, max_pending> pending_used{};

int register_pending(const std::string& path) {
  if (path.size() >= max_path) return -1;
  for (std::size_t k = 0; k < max_pending; ++k) {
    bool expected = false;
    if (pending_used[k].compare_exchange_strong(expected, true)) {
      std::memcpy(pending_paths[k].data(), path.c_str(), path.size() + 1);
      return static_cast<int>(k);
    }
  }
  return -1;
}

void unregister_pending(const std::string& path) {
  for (std::size_t k = 0; k < max_pending; ++k)
    if (pending_used[k] && path == pending_paths[k].data()) pending_used[k] = false;
}

extern "C" void on_interrupt(int sig) {
  for (std::size_t k = 0; k < max_pending; ++k)
    if (pending_used[k]) ::unlink(pending_paths[k].data());
  ::_exit(128 + sig);
}

}  // namespace

namespace {

// Whether `path` names something other than a regular file: a device, a named pipe, a
// socket (following links: /dev/stdout). Such a target is written into, never replaced.
bool is_stream(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

// Copies the complete temporary into the stream target (issue 25, item 1: `-o /dev/stdout`,
// a named pipe or a device node used to become a regular file).
void stream_into(const std::string& temporary, const std::string& target) {
  const int in = ::open(temporary.c_str(), O_RDONLY);
  if (in < 0)
    throw InputError(target, std::string("cannot read back the output: ") + std::strerror(errno));
  const int out = ::open(target.c_str(), O_WRONLY);
  if (out < 0) {
    const int e = errno;
    ::close(in);
    throw InputError(target, std::string("cannot open for writing: ") + std::strerror(e));
  }
  std::array<char, 1 << 16> buffer{};
  std::string failure;
  for (;;) {
    const ssize_t got = ::read(in, buffer.data(), buffer.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      failure = std::string("cannot read back the output: ") + std::strerror(errno);
      break;
    }
    if (got == 0) break;
    for (ssize_t done = 0; done < got;) {
      const ssize_t put = ::write(out, buffer.data() + done, static_cast<std::size_t>(got - done));
      if (put < 0 && errno == EINTR) continue;
      if (put < 0) {
        failure = std::string("write failed: ") + std::strerror(errno);
        break;
      }
      done += put;
    }
    if (!failure.empty()) break;
  }
  ::close(in);
  if (::close(out) != 0 && failure.empty())
    failure = std::string("write failed: ") + std::strerror(errno);
  if (!failure.empty()) throw InputError(target, failure);
}

}  // namespace

AtomicOutput::AtomicOutput(std::string target) : target_(std::move(target)) {
  namespace fs = std::filesystem;
  const fs::path t(target_);
  fs::path folder = t.parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  // A stream target (a device, a named pipe) is written into at commit: the temporary goes
  // where temporaries go, not into /dev.
  if (is_stream(target_)) folder = fs::temp_directory_path(ec);
  if (!fs::is_directory(folder, ec))
    throw InputError(target_, "output folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(t, ec)) throw InputError(target_, "output path is a folder, not a file");
  std::string pattern = (folder / ("." + t.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw InputError(target_, "cannot write in output folder '" + folder.string() +
                                  "': " + std::strerror(errno));
  ::close(fd);
  temporary_ = pattern;
  register_pending(temporary_);
}

AtomicOutput::~AtomicOutput() {
  if (!committed_ && !temporary_.empty()) {
    std::remove(temporary_.c_str());
    unregister_pending(temporary_);
  }
}

void AtomicOutput::commit() {
  if (is_stream(target_)) {
    stream_into(temporary_, target_);
    std::remove(temporary_.c_str());
    committed_ = true;
    unregister_pending(temporary_);
    return;
  }
  // Keep the permissions a plain create would give (mkstemp makes the file 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(temporary_.c_str(), 0666 & ~mask);
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0)
    throw InputError(
        target_, std::string("cannot rename temporary output into place: ") + std::strerror(errno));
  committed_ = true;
  unregister_pending(temporary_);
}

void write_file_atomically(const std::string& target, const std::string& bytes) {
  AtomicOutput out(target);
  {
    std::ofstream f(out.temporary_path(), std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) throw InputError(target, "write failed (disk full?)");
  }
  out.commit();
}

void install_interrupt_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

void remove_pending_temporaries() {
  for (std::size_t k = 0; k < max_pending; ++k)
    if (pending_used[k]) {
      ::unlink(pending_paths[k].data());
      pending_used[k] = false;
    }
}

}  // namespace sph::io
