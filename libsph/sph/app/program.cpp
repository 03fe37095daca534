#include "sph/app/program.hpp"

#include <H5Epublic.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/parallel/communicator.hpp"

namespace sph::app {

void configure(CLI::App& app, const std::string& program, const std::string& description) {
  app.name(program);
  app.description(description);
  app.set_version_flag("--version", program + " (sph toolchain) " SPH_VERSION);
  app.option_defaults()->always_capture_default();
}

int max_threads() {
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  return 16 * static_cast<int>(cores > 0 ? cores : 1);
}

namespace {
// A whole number in decimal, the whole text, in range of long long.
bool parse_whole(const std::string& text, long long& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(text.c_str(), &end, 10);
  return !text.empty() && *end == '\0' && errno != ERANGE;
}

std::string thread_count_error(const std::string& text) {
  long long v = 0;
  if (!parse_whole(text, v) || v < 1 || v > max_threads())
    return "must be a whole number from 1 to " + std::to_string(max_threads()) + " (16 per core" +
           " of this machine's " + std::to_string(max_threads() / 16) + "), got " + text;
  return {};
}
}  // namespace

CLI::Validator thread_count() {
  return CLI::Validator([](std::string& text) { return thread_count_error(text); }, "POSITIVE");
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v))
          return "must be a positive number, got " + text;
        return {};
      },
      "POSITIVE");
}

CLI::Validator at_least(long long lo) {
  return CLI::Validator(
      [lo](std::string& text) -> std::string {
        long long v = 0;
        if (!parse_whole(text, v) || v < lo)
          return "must be a whole number of at least " + std::to_string(lo) + ", got " + text;
        return {};
      },
      "");
}

CLI::Validator not_standard_output() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        struct stat out {
        }, target{};
        const bool same = path != "-" && ::fstat(STDOUT_FILENO, &out) == 0 &&
                          ::stat(path.c_str(), &target) == 0 && out.st_dev == target.st_dev &&
                          out.st_ino == target.st_ino;
        if (path == "-" || same)
          return "standard output carries the table; give a file name, got " + path;
        return {};
      },
      "");
}

void warn(const std::string& program, const std::string& message) {
  std::cerr << program << ": warning: " << message << '\n';
}

namespace {

// libgomp's default wait policy spins at every barrier. When the machine has more runnable
// threads than cores (another job, `ctest -j 2`, a pipe of two programs), a spinning thread
// holds a core the thread it waits for needs: measured here, a 4096-particle Sedov run took
// 5.2 s with spinning and 1.7 s with passive waiting on a loaded 2-core machine; on idle
// cores passive waiting costs a wake-up per barrier. libgomp reads OMP_WAIT_POLICY when it is
// loaded, before main, so the program sets it and executes itself again, once, unless the user
// chose a policy.
void prefer_passive_waiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  setenv("OMP_WAIT_POLICY", "passive", 1);
  execv("/proc/self/exe", argv);  // returns only on failure: then run with the default policy
}

}  // namespace

namespace {
// `icgen body ... --relax ...`: the one icgen command that runs a scene, so over ranks too.
bool relaxes_a_body(const std::string& program, int argc, char** argv) {
  if (program != "icgen" || argc < 2 || std::string(argv[1]) != "body") return false;
  for (int i = 2; i < argc; ++i)
    if (std::string(argv[i]) == "--relax") return true;
  return false;
}

int run_program(CLI::App& app, int argc, char** argv, const std::function<void()>& work) {
  const std::string program = app.get_name();
  // HDF5 would print its own error stack on every failed call; our errors say it in one line.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  io::install_interrupt_cleanup();
  // Subcommand callbacks run inside parse(): their errors are caught here too.
  try {
    if (const char* env = std::getenv("OMP_NUM_THREADS"); env != nullptr && *env != '\0') {
      // A list ("4,2") sets nested levels; its first entry is the count that matters here.
      std::string first(env);
      first = first.substr(0, first.find(','));
      const std::string why = thread_count_error(first);
      if (!why.empty()) throw UsageError("OMP_NUM_THREADS " + why);
    }
    // Over several MPI ranks only sphrun and `icgen body --relax` run (the others would race
    // on their outputs), and only in a build with MPI. Rank 0 speaks for all: the errors the ranks
    // meet are agreed before they are thrown (parallel::Communicator::first_message), so the others
    // are silenced rather than repeating each line.
    if (const int ranks = parallel::launched_size(); ranks > 1) {
      if (parallel::launched_rank() != 0) {
        if (!parallel::built_with_mpi()) return exit_ok;  // unconnected: rank 0 says it
        if (std::freopen("/dev/null", "w", stderr) == nullptr) return exit_failure;
      }
      if (!parallel::built_with_mpi() ||
          !(program == "sphrun" || relaxes_a_body(program, argc, argv)))
        throw InputError("mpirun", "started as " + std::to_string(ranks) + " MPI ranks: " +
                                       (parallel::built_with_mpi()
                                            ? program + " runs as one process (only sphrun "
                                                        "and icgen body --relax run over "
                                                        "several)"
                                            : std::string("this build has no MPI")) +
                                       "; start one process");
    }
    app.parse(argc, argv);
    work();
    return exit_ok;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    // CLI11 says "A subcommand is required" for `icgen bogus` too: name the word and the
    // subcommands instead (issue 25, item 12).
    const auto subcommands = app.get_subcommands([](const CLI::App*) { return true; });
    if (!subcommands.empty() && argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string names;
      for (const CLI::App* sub : subcommands)
        names += (names.empty() ? "" : ", ") + sub->get_name();
      what = std::string("unknown subcommand '") + argv[1] + "' (subcommands: " + names + ")";
    }
    std::cerr << program << ": error: " << what << "\n"
              << "Run with --help for more information.\n";
    io::remove_pending_temporaries();
    return exit_usage;
  } catch (const UsageError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    io::remove_pending_temporaries();
    return exit_usage;
  } catch (const InputError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
  } catch (const NumericalError& e) {
    std::cerr << program << ": error: numerical trouble: " << e.what() << "\n";
  } catch (const std::bad_alloc&) {
    std::cerr << program << ": error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
  }
  io::remove_pending_temporaries();
  return exit_failure;
}

}  // namespace

int run(CLI::App& app, int argc, char** argv, const std::function<void()>& work) {
  prefer_passive_waiting(argv);
  // MPI starts here when an MPI launcher started the process (after the re-execution above,
  // which must come first) and ends when the program returns.
  parallel::Session mpi(argc, argv);
  const int code = run_program(app, argc, argv, work);
  // Every rank ends here together (their errors are agreed), so that none is killed by
  // mpirun for its exit code before rank 0 has said why.
  if (const auto world = parallel::Communicator::world(); world.distributed()) world.barrier();
  return code;
}

}  // namespace sph::app
