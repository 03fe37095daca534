#pragma once
// Atomic outputs: a file is written under a temporary name in its target folder and renamed
// over the target only when complete, so an existing result is never half-overwritten, not on
// error and not on Ctrl-C (the interrupt handler removes pending temporaries, then exits).
#include <string>

namespace sph::io {

class AtomicOutput {
 public:
  /// Prepare to write `target`. Throws InputError naming the folder if it does not exist or
  /// is not writable (checked by creating the temporary file).
  explicit AtomicOutput(std::string target);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& target() const noexcept { return target_; }
  /// Where to write now.
  const std::string& temporary_path() const noexcept { return temporary_; }
  /// Rename the temporary over the target (atomic on POSIX within one file system). A target
  /// that exists and is not a regular file (a device such as /dev/stdout or /dev/null, a
  /// named pipe) is not replaced: the complete output is streamed into it.
  void commit();

 private:
  std::string target_, temporary_;
  bool committed_ = false;
};

/// Write `bytes` to `target` atomically.
void write_file_atomically(const std::string& target, const std::string& bytes);

/// SIGINT/SIGTERM/SIGHUP: remove pending temporaries, then exit with 128+signal.
void install_interrupt_cleanup();
/// Remove every temporary not yet committed (used on error paths).
void remove_pending_temporaries();

}  // namespace sph::io
