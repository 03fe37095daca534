#pragma once
// The processes of one run and the few collective operations the library needs. A program
// started by an MPI launcher (mpirun, mpiexec) in a build with MPI talks over MPI's world;
// any other start, or a build without MPI, is one process, for which every collective is the
// identity. Only exact operations are offered (integer sums, min, max, the exact accumulator,
// data exchange), so that a result never depends on how many ranks computed it (issue 22).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sph/parallel/exact_sum.hpp"

namespace sph::parallel {

/// True if the library was built with MPI.
bool built_with_mpi();
/// True if the environment says an MPI launcher started this process (OpenMPI's, MPICH's,
/// Slurm's PMI/PMIx variables), whether or not this build can talk to it.
bool launched_by_mpi();
/// The number of processes the launcher started (1 when not launched by one), and this
/// process's rank among them (0 when not launched by one).
int launched_size();
int launched_rank();

class Communicator {
 public:
  /// One process.
  Communicator() = default;
  /// MPI's world when MPI is initialised (Session), else one process.
  static Communicator world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  void barrier() const;
  /// Element-wise sums, in place (exact: integers).
  void sum(std::span<std::int64_t> values) const;
  std::int64_t sum(std::int64_t value) const;
  /// The exact sum of every rank's accumulator (the same bits on every rank).
  void sum(ExactSum& accumulator) const;
  /// Element-wise min and max, in place.
  void min(std::span<double> values) const;
  void max(std::span<double> values) const;
  double min(double value) const;
  double max(double value) const;
  std::int64_t min(std::int64_t value) const;
  /// True on every rank if `flag` is true on any (a failure one rank met, agreed by all).
  bool any(bool flag) const;
  /// The first non-empty `message` by rank (empty if every rank's is), the same on every rank:
  /// a failure one rank met, said once by all.
  std::string first_message(const std::string& message) const;
  /// Every rank's values concatenated in rank order (the counts may differ by rank).
  std::vector<std::int64_t> gather_all(std::span<const std::int64_t> values) const;
  /// The same for doubles, bit for bit.
  std::vector<double> gather_all(std::span<const double> values) const;
  /// The sum of `value` over the ranks before this one (where this rank's rows start in the
  /// ranks' concatenation).
  std::int64_t sum_before(std::int64_t value) const;
  /// Personalised all-to-all: `send[r]` goes to rank r (send.size() == size()); returns what
  /// each rank sent to this one, indexed by source rank.
  std::vector<std::vector<std::byte>> exchange(
      const std::vector<std::vector<std::byte>>& send) const;
  /// End every rank now (MPI_Abort); the serial communicator calls std::exit.
  [[noreturn]] void abort(int exit_code) const;

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

/// Initialises MPI for the lifetime of the object if launched_by_mpi() and built_with_mpi()
/// (threads: funnelled, OpenMP regions make no MPI calls); otherwise does nothing. A program
/// launched by mpirun in a build without MPI is refused by the caller, not here.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  bool active() const { return active_; }

 private:
  bool active_ = false;
};

}  // namespace sph::parallel
