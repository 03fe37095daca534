#pragma once
// The shell of every program: CLI11 parsing, --version, and the one-line error contract
// `PROGRAM: error: FILE: what is wrong (field, value)` with exit code 2 for usage errors and
// 1 for bad input or failed runs. No exception escapes to a stack trace or an abort.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace sph::app {

/// Exit codes shared by icgen, sphrun and analyze.
inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;  // bad input, failed run, numerical trouble
inline constexpr int exit_usage = 2;    // command line not understood

/// Set up `app` with the project's conventions (--version, error formatting).
void configure(CLI::App& app, const std::string& program, const std::string& description);

/// Parse argv into `app`, then call `run` (the program's work). Every error becomes one line
/// on standard error and an exit code. Also installs the signal handlers that remove
/// temporary output files on Ctrl-C (sph/io/atomic_file.hpp). Unless OMP_WAIT_POLICY or
/// GOMP_SPINCOUNT is set, first executes the program again with OMP_WAIT_POLICY=passive
/// (OpenMP threads sleep rather than spin at barriers: program.cpp says why). An
/// OMP_NUM_THREADS above max_threads() is an error naming it.
int run(CLI::App& app, int argc, char** argv, const std::function<void()>& run);

/// The most OpenMP threads a program accepts: 16 per core of this machine. Far more make the
/// OpenMP runtime fail (100000 crashed it) and cannot make a run faster.
int max_threads();
/// A CLI11 check for a thread count in [1, max_threads()], shown as POSITIVE in --help.
CLI::Validator thread_count();

/// A CLI11 check for a number > 0, shown as POSITIVE in --help like CLI::PositiveNumber, whose
/// message ("must be a positive number, got -5") does not print the 300-digit largest double.
CLI::Validator positive_number();

/// A CLI11 check for a whole number >= lo (counts, iterations, pixels), which adds nothing to
/// --help: "-1" for an unsigned option would otherwise wrap to 2^64 - 1.
CLI::Validator at_least(long long lo);

/// A CLI11 check for a second output beside a table on standard output (--write-ids): not
/// "-" and not standard output under another name (/dev/stdout), where the two would mix.
CLI::Validator not_standard_output();

/// Print `PROGRAM: warning: message` on standard error.
void warn(const std::string& program, const std::string& message);

}  // namespace sph::app
