// Atomic outputs (io/atomic_file.hpp): a regular target is replaced whole, or not at all; a
// target that is not a regular file (a named pipe, a device node) is written into and stays
// what it is (issue 25, item 1: `-o /dev/stdout` used to replace /dev/stdout by a file).
#include "sph/io/atomic_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "support/temp_dir.hpp"

namespace {

bool is_fifo(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicOutput, ReplacesARegularFileWholeAndLeavesNoTemporary) {
  sph::test::TempDir dir;
  const std::string target = dir.file("out.txt");
  sph::io::write_file_atomically(target, "old");
  sph::io::write_file_atomically(target, "new contents");
  EXPECT_EQ(read_all(target), "new contents");
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no .tmp left beside it
}

TEST(AtomicOutput, StreamsIntoANamedPipeAndKeepsIt) {
  sph::test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Both ends opened here first, so that nothing blocks: the test's own writer end keeps the
  // reader from seeing the end of the stream before the output arrives, and, were the pipe
  // replaced by a file, lets the reader end (with nothing read) rather than hang.
  const int read_end = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(read_end, 0);
  const int own_writer = ::open(fifo.c_str(), O_WRONLY);
  ASSERT_GE(own_writer, 0);
  ::fcntl(read_end, F_SETFL, ::fcntl(read_end, F_GETFL) & ~O_NONBLOCK);
  std::string received;
  std::thread reader([&] {
    char buffer[4096];
    for (ssize_t got; (got = ::read(read_end, buffer, sizeof buffer)) > 0;)
      received.append(buffer, static_cast<std::size_t>(got));
  });
  const std::string bytes(200000, 'x');  // more than a pipe's buffer
  sph::io::write_file_atomically(fifo, bytes);
  ::close(own_writer);
  reader.join();
  ::close(read_end);
  EXPECT_EQ(received.size(), bytes.size());
  EXPECT_EQ(received, bytes);
  EXPECT_TRUE(is_fifo(fifo)) << "the pipe was replaced";
}

TEST(AtomicOutput, StreamsIntoADeviceNodeAndKeepsIt) {
  if (::geteuid() != 0) GTEST_SKIP() << "making a device node needs root (CI runs as root)";
  sph::test::TempDir dir;
  const std::string null = dir.file("null");
  ASSERT_EQ(::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);  // as /dev/null
  sph::io::write_file_atomically(null, "discarded");
  struct stat st {};
  ASSERT_EQ(::stat(null.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced by a regular file";
}

}  // namespace
