#include "sph/parallel/communicator.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef SPH_HAVE_MPI
#include <mpi.h>
#endif

namespace sph::parallel {
namespace {
// The variables the common launchers set in every process they start.
constexpr const char* size_variables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE",
                                          "MPI_LOCALNRANKS", "SLURM_NTASKS"};
constexpr const char* rank_variables[] = {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"};

#ifdef SPH_HAVE_MPI
bool mpi_running() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised != 0 && finalised == 0;
}

int to_int(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("parallel: a message of " + std::to_string(n) +
                            " elements exceeds MPI's int count");
  return static_cast<int>(n);
}
#endif

// Element-wise in-place reduction over MPI's world (called only when MPI runs).
enum class Operation { sum_int64, min_int64, min_double, max_double };
void reduce(void* values, std::size_t n, Operation op) {
#ifdef SPH_HAVE_MPI
  if (n == 0) return;
  const bool integer = op == Operation::sum_int64 || op == Operation::min_int64;
  const MPI_Op mpi_op = op == Operation::sum_int64    ? MPI_SUM
                        : op == Operation::max_double ? MPI_MAX
                                                      : MPI_MIN;
  MPI_Allreduce(MPI_IN_PLACE, values, to_int(n), integer ? MPI_INT64_T : MPI_DOUBLE, mpi_op,
                MPI_COMM_WORLD);
#else
  (void)values;
  (void)n;
  (void)op;
#endif
}
}  // namespace

bool built_with_mpi() {
#ifdef SPH_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool launched_by_mpi() {
  for (const char* name : rank_variables)
    if (std::getenv(name) != nullptr) return true;
  return false;
}

int launched_size() {
  if (!launched_by_mpi()) return 1;
  for (const char* name : size_variables)
    if (const char* v = std::getenv(name); v != nullptr) {
      const long n = std::strtol(v, nullptr, 10);
      if (n >= 1) return static_cast<int>(n);
    }
  return 1;
}

int launched_rank() {
  for (const char* name : rank_variables)
    if (const char* v = std::getenv(name); v != nullptr) {
      const long r = std::strtol(v, nullptr, 10);
      if (r >= 0) return static_cast<int>(r);
    }
  return 0;
}

Communicator Communicator::world() {
  Communicator c;
#ifdef SPH_HAVE_MPI
  if (mpi_running()) {
    c.mpi_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  }
#endif
  return c;
}

void Communicator::barrier() const {
#ifdef SPH_HAVE_MPI
  if (mpi_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void Communicator::sum(std::span<std::int64_t> values) const {
  if (mpi_) reduce(values.data(), values.size(), Operation::sum_int64);
}

std::int64_t Communicator::sum(std::int64_t value) const {
  sum(std::span<std::int64_t>(&value, 1));
  return value;
}

void Communicator::sum(ExactSum& accumulator) const {
  if (!mpi_) return;
  accumulator.normalise();
  sum(accumulator.words());
  accumulator.normalise();
}

void Communicator::min(std::span<double> values) const {
  if (mpi_) reduce(values.data(), values.size(), Operation::min_double);
}

void Communicator::max(std::span<double> values) const {
  if (mpi_) reduce(values.data(), values.size(), Operation::max_double);
}

double Communicator::min(double value) const {
  min(std::span<double>(&value, 1));
  return value;
}

double Communicator::max(double value) const {
  max(std::span<double>(&value, 1));
  return value;
}

std::int64_t Communicator::min(std::int64_t value) const {
  if (mpi_) reduce(&value, 1, Operation::min_int64);
  return value;
}

bool Communicator::any(bool flag) const {
  return sum(std::int64_t{flag ? 1 : 0}) > 0;
}

std::string Communicator::first_message(const std::string& message) const {
  if (!mpi_) return message;
  const auto n = static_cast<std::size_t>(size_);
  std::vector<std::vector<std::byte>> send(n);
  const auto* b = reinterpret_cast<const std::byte*>(message.data());
  for (auto& s : send) s.assign(b, b + message.size());
  for (const auto& got : exchange(send))
    if (!got.empty()) return std::string(reinterpret_cast<const char*>(got.data()), got.size());
  return {};
}

std::int64_t Communicator::sum_before(std::int64_t value) const {
  const std::vector<std::int64_t> all = gather_all(std::vector<std::int64_t>{value});
  std::int64_t before = 0;
  for (int r = 0; r < rank_; ++r) before += all[static_cast<std::size_t>(r)];
  return before;
}

std::vector<double> Communicator::gather_all(std::span<const double> values) const {
  static_assert(sizeof(double) == sizeof(std::int64_t));
  std::vector<std::int64_t> bits(values.size());
  if (!bits.empty()) std::memcpy(bits.data(), values.data(), values.size_bytes());
  const std::vector<std::int64_t> all = gather_all(std::span<const std::int64_t>(bits));
  std::vector<double> out(all.size());
  if (!out.empty()) std::memcpy(out.data(), all.data(), out.size() * sizeof(double));
  return out;
}

std::vector<std::int64_t> Communicator::gather_all(std::span<const std::int64_t> values) const {
  if (!mpi_) return {values.begin(), values.end()};
#ifdef SPH_HAVE_MPI
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(counts.size());
  const int mine = to_int(values.size());
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = to_int(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  std::vector<std::int64_t> all(total);
  MPI_Allgatherv(values.data(), mine, MPI_INT64_T, all.data(), counts.data(), offsets.data(),
                 MPI_INT64_T, MPI_COMM_WORLD);
  return all;
#else
  return {};
#endif
}

std::vector<std::vector<std::byte>> Communicator::exchange(
    const std::vector<std::vector<std::byte>>& send) const {
  if (send.size() != static_cast<std::size_t>(size_))
    throw std::logic_error("Communicator::exchange: one buffer per rank expected");
  if (!mpi_) return send;
#ifdef SPH_HAVE_MPI
  const auto ranks = static_cast<std::size_t>(size_);
  std::vector<std::int64_t> send_bytes(ranks), receive_bytes(ranks);
  for (std::size_t r = 0; r < ranks; ++r) send_bytes[r] = static_cast<std::int64_t>(send[r].size());
  MPI_Alltoall(send_bytes.data(), 1, MPI_INT64_T, receive_bytes.data(), 1, MPI_INT64_T,
               MPI_COMM_WORLD);
  // Point to point, so that no rank's total has to fit an int: each buffer is one message
  // (or several, below 1 GiB each).
  constexpr std::size_t piece = std::size_t{1} << 30;
  std::vector<std::vector<std::byte>> received(ranks);
  std::vector<MPI_Request> requests;
  for (std::size_t r = 0; r < ranks; ++r) {
    received[r].resize(static_cast<std::size_t>(receive_bytes[r]));
    for (std::size_t at = 0; at < received[r].size(); at += piece) {
      requests.emplace_back();
      MPI_Irecv(received[r].data() + at, to_int(std::min(piece, received[r].size() - at)), MPI_BYTE,
                static_cast<int>(r), 0, MPI_COMM_WORLD, &requests.back());
    }
  }
  for (std::size_t r = 0; r < ranks; ++r)
    for (std::size_t at = 0; at < send[r].size(); at += piece) {
      requests.emplace_back();
      // MPI_Isend takes a non-const buffer in MPI-2 headers; it does not write to it.
      MPI_Isend(const_cast<std::byte*>(send[r].data() + at),
                to_int(std::min(piece, send[r].size() - at)), MPI_BYTE, static_cast<int>(r), 0,
                MPI_COMM_WORLD, &requests.back());
    }
  MPI_Waitall(to_int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  return received;
#else
  return {};
#endif
}

void Communicator::abort(int exit_code) const {
#ifdef SPH_HAVE_MPI
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

Session::Session(int& argc, char**& argv) {
#ifdef SPH_HAVE_MPI
  if (launched_by_mpi() && !mpi_running()) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    // An MPI error (a rank gone, a message cut) ends every rank rather than leaving the
    // others waiting in a collective.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
    active_ = true;
  }
#else
  (void)argc;
  (void)argv;
#endif
}

Session::~Session() {
#ifdef SPH_HAVE_MPI
  if (active_ && mpi_running()) MPI_Finalize();
#endif
}

}  // namespace sph::parallel
