#pragma once
// Errors that reach the user. Programs turn them into one line,
// `PROGRAM: error: FILE: what is wrong (field, value)`, and an exit code:
// UsageError -> 2, InputError and NumericalError -> 1 (see sph/app/program.hpp).
#include <stdexcept>
#include <string>

namespace sph {

/// Bad input: a file, a field or a value that cannot be used. `where` is the file (or
/// the scene, or the command-line option); the message says what is wrong and with what.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(where) {}
  const std::string& where() const noexcept { return where_; }

 private:
  std::string where_;
};

/// A command line that cannot be understood (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped by numerical trouble (NaN/inf, non-positive density or energy, a collapsing
/// time step). The message names the particle, the step and the time.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sph
