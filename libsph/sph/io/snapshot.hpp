#pragma once
// Snapshots and initial conditions in SWIFT's HDF5 layout (SWIFT docs: "Initial Conditions",
// "Snapshots"): /Header (Gadget-2 attributes plus Dimension), /Units (cgs conversion of the
// base units), /RuntimePars, /Parameters (the run's parameters as string attributes), and
// /PartType0/<dataset> per field. Writing uses SWIFT's snapshot names (SmoothingLengths,
// InternalEnergies, ...); reading accepts the snapshot names and SWIFT's IC names
// (SmoothingLength, InternalEnergy, Density, ...), converting from the file's /Units to SI.
// A path of "-" means standard output (write) or standard input (read), through HDF5
// in-memory file images, so that programs chain in pipelines.
// A pool field (the flaw thresholds, ActivationThresholds) is a 1D dataset of its own length,
// written with its index fields NumFlaws and FirstFlawIndices (all three or none), as SWIFT
// writes them. Read without FirstFlawIndices, it is taken as a ragged array in particle
// order (first = prefix sums of NumFlaws), or, shaped (N, K), as row i holding particle i's
// NumFlaws[i] <= K thresholds (first = i K; kept flattened).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/kernels/kernel_type.hpp"

namespace sph::io {

struct SnapshotHeader {
  double time = 0.0;                        ///< simulated time, s
  std::array<double, 3> box_size{0, 0, 0};  ///< periodic box, or the extent SWIFT should use
  bool periodic = false;
  int dimension = 3;
  bool dimension_in_file = false;  ///< read: the file's /Header has Dimension (else 3 assumed)
};

struct Snapshot {
  Particles particles;
  SnapshotHeader header;
  /// Run parameters, written as string attributes of /Parameters ("section:key" -> value),
  /// as SWIFT records its parameter file, so a file is self-describing.
  std::vector<std::pair<std::string, std::string>> parameters;
};

struct ReadOptions {
  /// Fields that must be present; a file without one is rejected, naming the dataset.
  std::vector<Field> required{Field::position,         Field::velocity,        Field::mass,
                              Field::smoothing_length, Field::internal_energy, Field::particle_id};
  /// Check every value (finite, positive masses and smoothing lengths, unique IDs, known
  /// material IDs, pools' indices and thresholds). Only for trusted internal round trips may
  /// this be switched off (a pool's missing index or count dataset is refused regardless).
  bool validate = true;
  /// Checks above the file layer, called with the particles and the file's name after
  /// `validate` (e.g. eos::check_material_ids: the file layer knows no materials).
  std::function<void(const Particles&, const std::string&)> check;
  /// Read only share `share_index` of `share_count` equal, consecutive row ranges (rows
  /// [N k/P, N (k+1)/P)): each MPI rank reads its own part of an initial-conditions file
  /// (issue 22). The checks then see that part only (IDs are unique within it). A pool
  /// (flaw thresholds) written 1D with both index datasets, as write_snapshot writes it, is
  /// read as the range of entries the share's particles address; in SWIFT's other layouts
  /// ((N, K), or without FirstFlawIndices) the file is read whole and narrowed.
  std::size_t share_index = 0, share_count = 1;
};

/// Read a snapshot or IC file ("-" reads standard input). Throws InputError naming the file,
/// the dataset and the bad value on anything that cannot be used. Fields the file holds but
/// this toolchain does not know are skipped.
Snapshot read_snapshot(const std::string& path, const ReadOptions& options = {});

/// An upper estimate of the file write_snapshot would write: the datasets' bytes plus HDF5's
/// metadata (measured 12-22 kB on 200 to 10 000 particles; 64 kB and 2% are the margin).
std::uint64_t estimated_file_bytes(const Particles& particles, const std::vector<Field>& extra = {},
                                   const std::vector<Field>& excluded = {});
/// The datasets' bytes alone, and the estimate from them (for a file several processes write).
std::uint64_t dataset_bytes(const Particles& particles, const std::vector<Field>& extra = {},
                            const std::vector<Field>& excluded = {});
std::uint64_t estimated_file_bytes_for(std::uint64_t dataset_bytes);

/// Only a file's /Parameters (a run's record), without reading its particles.
std::vector<std::pair<std::string, std::string>> read_parameters(const std::string& path);

/// The kernel the run used (its /Parameters hydro:kernel), else Wendland C2 (the default of
/// [hydro] and of SWIFT's planetary scheme).
kernels::KernelType run_kernel(const Snapshot& snapshot);

/// Write every allocated field that snapshots carry (FieldInfo::written), atomically ("-"
/// writes standard output). `extra_fields` forces fields not normally written;
/// `excluded_fields` leaves out fields that would be (e.g. potentials not asked for).
void write_snapshot(const std::string& path, const Snapshot& snapshot,
                    const std::vector<Field>& extra_fields = {},
                    const std::vector<Field>& excluded_fields = {});

/// The largest piece of a dataset that one write call moves (MPI-IO counts in an int).
inline constexpr std::uint64_t default_piece_bytes = std::uint64_t{1} << 30;

/// One process's part of a snapshot file that several write together (issue 22): its
/// particles are rows [first_row, first_row + n) of the file's total_rows, and each pool's
/// entries start at pools[pool].first of pools[pool].total. `largest_share` and
/// pools[].largest are the most any process writes (all then make the same write calls).
struct FilePart {
  struct Pool {
    std::uint64_t first = 0, total = 0, largest = 0;
  };
  std::uint64_t first_row = 0, total_rows = 0, largest_share = 0;
  std::array<Pool, field_count> pools{};  ///< indexed by the pool's Field
  std::uint64_t piece_bytes = default_piece_bytes;
  /// MPI's world writes the file together (the MPI-IO driver, collective transfers); every
  /// process calls write_snapshot_part with the same path, header, parameters and fields.
  bool collective = false;
};
/// The part that is the whole file, for one process.
FilePart whole_file(const Particles& particles);
/// True if this build's HDF5 has the MPI-IO driver (the OpenMPI build of HDF5).
bool collective_writes_available();
/// Write this process's part of a snapshot straight to `file` (no temporary, no rename: the
/// caller's AtomicOutput does that); `name` is the target named in messages. A file written
/// in parts is the whole file write_snapshot writes, byte for byte, for any division.
void write_snapshot_part(const std::string& file, const std::string& name, const Snapshot& local,
                         const FilePart& part, const std::vector<Field>& extra_fields = {},
                         const std::vector<Field>& excluded_fields = {});

/// The particles as a snapshot file of them holds them: the fields write_snapshot writes
/// (FieldInfo::written, less `excluded_fields`), the others released.
Particles written_fields(const Particles& particles,
                         const std::vector<Field>& excluded_fields = {});

/// The bytes of the HDF5 file that write_snapshot would write (for streams and tests).
std::string snapshot_to_bytes(const Snapshot& snapshot, const std::vector<Field>& extra_fields = {},
                              const std::vector<Field>& excluded_fields = {});
/// Parse an HDF5 file image; `name` is used in messages.
Snapshot snapshot_from_bytes(const std::string& bytes, const std::string& name,
                             const ReadOptions& options = {});

/// Check particle values as read_snapshot does (finite, positive masses and smoothing
/// lengths, unique IDs; each pool's indices inside it and each particle's entries finite,
/// >= 0 and ascending); `where` names the source in messages.
void validate_particles(const Particles& particles, const std::string& where);

}  // namespace sph::io
