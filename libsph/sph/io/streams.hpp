#pragma once
// Standard streams as files: "-" reads all of standard input or writes to standard output.
#include <string>

namespace sph::io {

/// True for the name that means a standard stream.
inline bool is_stream(const std::string& path) { return path == "-"; }
/// All of standard input, as bytes.
std::string read_standard_input();
/// Write bytes to standard output and flush; throws if the pipe is closed.
void write_standard_output(const std::string& bytes);
/// All of a file's bytes; throws InputError naming the file if it cannot be read.
std::string read_file(const std::string& path);

}  // namespace sph::io
