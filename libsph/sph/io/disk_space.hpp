#pragma once
// Full disks (issue 25, items 2 and 4): an output that cannot fit is refused before it is
// written, with the file, the space it needs and the space there is; and a written file is
// checked before it is renamed over a good one.
//   - require_space: the free space of the file's file system (statvfs) must hold `bytes`, so
//     that a writer that cannot report a full disk well (HDF5 crashes at exit after a failed
//     write) does not meet one. (Not a reservation: fallocate would keep blocks beyond the
//     file's end; a disk filled by someone else meanwhile still fails the write, loudly.)
//   - require_tail: the file ends with `tail` (a VTK XML file's closing tag), so that a file
//     cut short by a full disk is not taken for a complete one.
#include <cstdint>
#include <string>
#include <string_view>

namespace sph::io {

/// InputError(target) "no space left on the device: the file needs about X MB, Y MB free" if
/// the file system of `path` (an existing file or folder) cannot hold `bytes` more.
/// `subject` names what needs the space in the message.
void require_space(const std::string& path, std::uint64_t bytes, const std::string& target,
                   const std::string& subject = "the file");

/// InputError(target) if `path` does not end with `tail` (trailing whitespace ignored).
void require_tail(const std::string& path, std::string_view tail, const std::string& target);

}  // namespace sph::io
