// Writing snapshots (snapshot.hpp): one process's whole file, or its part of a file that MPI's
// ranks write together through HDF5's MPI-IO driver (issue 22). Both go through one path, with
// every dataset allocated when it is created, so a file's bytes do not depend on how many
// processes wrote it.
#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/disk_space.hpp"
#include "sph/io/hdf5_handle.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/streams.hpp"

#ifdef H5_HAVE_PARALLEL
#include <mpi.h>
#endif

namespace sph::io {
using detail::Handle;

namespace {

constexpr int gadget_types = 6;  // Gadget-2 particle types; SWIFT accepts 6-element arrays
const char* const particle_group = "/PartType0";  // SWIFT's gas particles

// ---- writing helpers --------------------------------------------------------------------

void write_attribute(hid_t loc, const char* name, hid_t mem_type, const void* data, hsize_t count) {
  Handle space = detail::dataspace_handle(count == 1 ? H5Screate(H5S_SCALAR)
                                                     : H5Screate_simple(1, &count, nullptr));
  hid_t file_type = mem_type == H5T_NATIVE_DOUBLE  ? H5T_IEEE_F64LE
                    : mem_type == H5T_NATIVE_FLOAT ? H5T_IEEE_F32LE
                    : mem_type == H5T_NATIVE_INT   ? H5T_STD_I32LE
                    : mem_type == H5T_NATIVE_LLONG ? H5T_STD_I64LE
                    : mem_type == H5T_NATIVE_UINT  ? H5T_STD_U32LE
                                                   : mem_type;
  Handle attr =
      detail::attribute_handle(H5Acreate2(loc, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr, mem_type, data) < 0)
    throw std::runtime_error(std::string("HDF5: cannot write attribute ") + name);
}

void write_double(hid_t loc, const char* name, double v) {
  write_attribute(loc, name, H5T_NATIVE_DOUBLE, &v, 1);
}
void write_float(hid_t loc, const char* name, float v) {
  write_attribute(loc, name, H5T_NATIVE_FLOAT, &v, 1);
}
void write_int(hid_t loc, const char* name, int v) {
  write_attribute(loc, name, H5T_NATIVE_INT, &v, 1);
}

void write_string(hid_t loc, const char* name, const std::string& value) {
  Handle type = detail::type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  Handle space = detail::dataspace_handle(H5Screate(H5S_SCALAR));
  Handle attr =
      detail::attribute_handle(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT));
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (!attr.valid() || H5Awrite(attr, type, padded.data()) < 0)
    throw std::runtime_error(std::string("HDF5: cannot write attribute ") + name);
}

// Object creation without HDF5's default modification times in the object headers: the same
// snapshot then always gives the same bytes (a resumed run's files match the uninterrupted
// run's; a comparison of two writes a second apart does not see the clock).
Handle untimed_creation(hid_t plist_class) {
  Handle plist = detail::plist_handle(H5Pcreate(plist_class));
  if (!plist.valid() || H5Pset_obj_track_times(plist, false) < 0)
    throw std::runtime_error("HDF5: cannot make an object creation property list");
  return plist;
}

Handle make_group(hid_t loc, const char* name) {
  const Handle gcpl = untimed_creation(H5P_GROUP_CREATE);
  Handle g = detail::group_handle(H5Gcreate2(loc, name, H5P_DEFAULT, gcpl, H5P_DEFAULT));
  if (!g.valid()) throw std::runtime_error(std::string("HDF5: cannot create group ") + name);
  return g;
}

// SWIFT's unit expression, e.g. "[ g cm^-3 ]", for a field written in SI.
std::string unit_expression(const Dimension& d) {
  std::ostringstream s;
  auto term = [&](const char* unit, double e) {
    if (e == 0) return;
    s << ' ' << unit;
    if (e != 1) s << '^' << e;
  };
  term("g", d.mass);
  term("cm", d.length);
  term("s", d.time);
  term("K", d.temperature);
  const std::string body = s.str();
  return body.empty() ? "[ - ]" : "[" + body + " ]";
}

double si_to_cgs(const Dimension& d) {
  return std::pow(units::si_mass_in_cgs, d.mass) * std::pow(units::si_length_in_cgs, d.length) *
         std::pow(units::si_time_in_cgs, d.time) *
         std::pow(units::si_temperature_in_cgs, d.temperature);
}

/// The pool field that `f` indexes (first or count), if any.
std::optional<Field> pool_indexed_by(Field f) {
  for (const auto& fi : all_fields())
    if (fi.kind == FieldKind::pool) {
      const PoolIndex ix = pool_index_of(fi.field);
      if (ix.first == f || ix.count == f) return fi.field;
    }
  return std::nullopt;
}

// This process's rows of a dataset: rows [first, first + count) of `total`, where no
// process writes more than `largest` (every process then makes the same number of write calls,
// as collective transfers need).
struct Share {
  hsize_t first = 0, count = 0, total = 0, largest = 0;
};

// Writes a share of a dataset of rows of `width` values in pieces of at most `piece_bytes`
// (MPI-IO counts bytes in an int: SWIFT writes in pieces under 2 GB for the same reason).
// `rows(begin, end, scratch)` points at rows [begin, end) of the share, laid out row-major
// (in `scratch` if they must be assembled).
template <class T, class Rows>
void write_rows(hid_t dataset, hid_t memory_type, hsize_t width, const Share& share,
                const FilePart& part, hid_t transfer, Rows&& rows) {
  const hsize_t row_bytes = width * sizeof(T);
  const hsize_t per_piece = std::max<hsize_t>(1, part.piece_bytes / row_bytes);
  const hsize_t pieces = (share.largest + per_piece - 1) / per_piece;
  const int rank = width > 1 ? 2 : 1;
  std::vector<T> scratch;
  for (hsize_t k = 0; k < pieces; ++k) {
    const hsize_t begin = std::min(share.count, k * per_piece);
    const hsize_t end = std::min(share.count, begin + per_piece);
    const hsize_t start[2] = {share.first + begin, 0}, count[2] = {end - begin, width};
    Handle file_space = detail::dataspace_handle(H5Dget_space(dataset));
    Handle memory_space = detail::dataspace_handle(H5Screate_simple(rank, count, nullptr));
    if (end > begin) {
      H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    } else {
      H5Sselect_none(file_space);
      H5Sselect_none(memory_space);
    }
    const T nothing{};
    const T* data = end > begin ? rows(begin, end, scratch) : &nothing;
    if (H5Dwrite(dataset, memory_type, memory_space, file_space, transfer, data) < 0)
      throw std::runtime_error("HDF5: cannot write dataset rows");
  }
}

void write_field(hid_t group, const Particles& p, Field f, const FilePart& part, hid_t transfer) {
  const FieldInfo& fi = info(f);
  const std::string name(fi.swift_name);
  // Early allocation with no fill: every dataset's place in the file is fixed when it is
  // created, so the bytes do not depend on how many processes wrote it, or in how many pieces.
  const Handle dcpl = untimed_creation(H5P_DATASET_CREATE);
  if (H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY) < 0 ||
      H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) < 0)
    throw std::runtime_error("HDF5: cannot set the allocation of dataset " + name);
  const int comps = component_count(fi.kind);
  const bool is_pool = fi.kind == FieldKind::pool;
  const FilePart::Pool& in_pool = part.pools[static_cast<std::size_t>(f)];
  const Share share = is_pool
                          ? Share{in_pool.first, p.pool(f).size(), in_pool.total, in_pool.largest}
                          : Share{part.first_row, p.size(), part.total_rows, part.largest_share};
  const hsize_t width = is_pool ? 1 : static_cast<hsize_t>(comps);
  const hsize_t dims[2] = {share.total, width};
  Handle space = detail::dataspace_handle(H5Screate_simple(width > 1 ? 2 : 1, dims, nullptr));
  // SWIFT stores MaterialIDs as 32-bit int and ParticleIDs as 64-bit integers.
  const bool narrow = f == Field::material_id;
  const hid_t file_type =
      fi.kind == FieldKind::integer ? (narrow ? H5T_STD_I32LE : H5T_STD_I64LE) : H5T_IEEE_F64LE;
  Handle dataset = detail::dataset_handle(
      H5Dcreate2(group, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  if (!dataset.valid()) throw std::runtime_error("HDF5: cannot create dataset " + name);
  try {
    if (is_pool) {  // a 1D dataset of its own length (SWIFT's strength layout)
      const auto values = p.pool(f);
      write_rows<double>(dataset, H5T_NATIVE_DOUBLE, 1, share, part, transfer,
                         [&](hsize_t b, hsize_t, std::vector<double>&) { return &values[b]; });
    } else if (comps > 1) {  // vectors (N, 3) and symmetric tensors (N, 6), as SWIFT writes them
      write_rows<double>(dataset, H5T_NATIVE_DOUBLE, width, share, part, transfer,
                         [&](hsize_t b, hsize_t e, std::vector<double>& buffer) {
                           buffer.resize(width * (e - b));
                           for (int c = 0; c < comps; ++c) {
                             const auto v = p.component(f, c);
                             for (hsize_t i = b; i < e; ++i) buffer[width * (i - b) + c] = v[i];
                           }
                           return buffer.data();
                         });
    } else if (fi.kind == FieldKind::real) {
      const auto values = p.real(f);
      write_rows<double>(dataset, H5T_NATIVE_DOUBLE, 1, share, part, transfer,
                         [&](hsize_t b, hsize_t, std::vector<double>&) { return &values[b]; });
    } else if (narrow) {
      const auto values = p.integer(f);
      write_rows<int>(dataset, H5T_NATIVE_INT, 1, share, part, transfer,
                      [&](hsize_t b, hsize_t e, std::vector<int>& buffer) {
                        buffer.assign(values.begin() + b, values.begin() + e);
                        return buffer.data();
                      });
    } else {
      // A pool's first indices point into this process's entries: in the file, past those of
      // the processes before it.
      const std::optional<Field> pool = pool_indexed_by(f);
      const std::int64_t offset =
          pool && pool_index_of(*pool).first == f
              ? static_cast<std::int64_t>(part.pools[static_cast<std::size_t>(*pool)].first)
              : 0;
      const auto values = p.integer(f);
      write_rows<std::int64_t>(dataset, H5T_NATIVE_INT64, 1, share, part, transfer,
                               [&](hsize_t b, hsize_t e, std::vector<std::int64_t>& buffer) {
                                 if (offset == 0) return &values[b];
                                 buffer.resize(e - b);
                                 for (hsize_t i = b; i < e; ++i) buffer[i - b] = values[i] + offset;
                                 return static_cast<const std::int64_t*>(buffer.data());
                               });
    }
  } catch (const std::runtime_error&) {
    throw std::runtime_error("HDF5: cannot write dataset " + name);
  }
  // SWIFT's per-dataset unit metadata (swiftsim io_write_attribute_* in common_io.c).
  const double factor = si_to_cgs(fi.dimension);
  write_double(dataset, "Conversion factor to CGS (not including cosmological corrections)",
               factor);
  write_double(dataset, "Conversion factor to physical CGS (including cosmological corrections)",
               factor);
  write_float(dataset, "U_M exponent", static_cast<float>(fi.dimension.mass));
  write_float(dataset, "U_L exponent", static_cast<float>(fi.dimension.length));
  write_float(dataset, "U_t exponent", static_cast<float>(fi.dimension.time));
  write_float(dataset, "U_I exponent", 0.0f);
  write_float(dataset, "U_T exponent", static_cast<float>(fi.dimension.temperature));
  write_float(dataset, "a-scale exponent", 0.0f);
  write_float(dataset, "h-scale exponent", 0.0f);
  write_string(dataset, "Expression for physical CGS units", unit_expression(fi.dimension));
  write_string(dataset, "Description", std::string(fi.description));
}

/// Whether field f is among the fields written: snapshots' fields and `extra`, less `excluded`.
bool listed_for_writing(Field f, const std::vector<Field>& extra,
                        const std::vector<Field>& excluded) {
  auto listed = [f](const std::vector<Field>& list) {
    return std::find(list.begin(), list.end(), f) != list.end();
  };
  return (info(f).written || listed(extra)) && !listed(excluded);
}

/// Whether a file of particles `p` carries field f (write_contents, estimated_file_bytes and
/// written_fields agree through this): an allocated field listed for writing, except that a
/// pool and its two index fields are written together or not at all (a reader needs all
/// three: NumFlaws without ActivationThresholds is refused).
bool writes_field(const Particles& p, Field f, const std::vector<Field>& extra,
                  const std::vector<Field>& excluded) {
  auto listed = [&](Field g) { return p.has(g) && listed_for_writing(g, extra, excluded); };
  if (!listed(f)) return false;
  const std::optional<Field> pool =
      info(f).kind == FieldKind::pool ? std::optional<Field>(f) : pool_indexed_by(f);
  if (!pool) return true;
  const PoolIndex ix = pool_index_of(*pool);
  return listed(*pool) && listed(ix.first) && listed(ix.count);
}

void write_contents(hid_t file, const Snapshot& s, const FilePart& part, hid_t transfer,
                    const std::vector<Field>& extra, const std::vector<Field>& excluded) {
  const Particles& p = s.particles;
  {
    Handle header = make_group(file, "/Header");
    write_attribute(header, "BoxSize", H5T_NATIVE_DOUBLE, s.header.box_size.data(), 3);
    long long counts[gadget_types] = {static_cast<long long>(part.total_rows), 0, 0, 0, 0, 0};
    long long zeros[gadget_types] = {0, 0, 0, 0, 0, 0};
    double masses[gadget_types] = {0, 0, 0, 0, 0, 0};
    write_attribute(header, "NumPart_ThisFile", H5T_NATIVE_LLONG, counts, gadget_types);
    write_attribute(header, "NumPart_Total", H5T_NATIVE_LLONG, counts, gadget_types);
    write_attribute(header, "NumPart_Total_HighWord", H5T_NATIVE_LLONG, zeros, gadget_types);
    write_attribute(header, "MassTable", H5T_NATIVE_DOUBLE, masses, gadget_types);
    write_double(header, "Time", s.header.time);
    write_double(header, "Redshift", 0.0);
    write_int(header, "NumFilesPerSnapshot", 1);
    write_int(header, "Flag_Entropy_ICs", 0);
    write_int(header, "Dimension", s.header.dimension);
  }
  {
    Handle units = make_group(file, "/Units");
    write_double(units, "Unit mass in cgs (U_M)", units::si_mass_in_cgs);
    write_double(units, "Unit length in cgs (U_L)", units::si_length_in_cgs);
    write_double(units, "Unit time in cgs (U_t)", units::si_time_in_cgs);
    write_double(units, "Unit current in cgs (U_I)", units::si_current_in_cgs);
    write_double(units, "Unit temperature in cgs (U_T)", units::si_temperature_in_cgs);
  }
  {
    Handle runtime = make_group(file, "/RuntimePars");
    write_int(runtime, "PeriodicBoundariesOn", s.header.periodic ? 1 : 0);
  }
  {
    Handle code = make_group(file, "/Code");
    write_string(code, "Code", "sph toolchain (libsph)");
    write_string(code, "Version", SPH_VERSION);
  }
  {
    Handle params = make_group(file, "/Parameters");
    for (const auto& [key, value] : s.parameters) write_string(params, key.c_str(), value);
  }
  Handle group = make_group(file, particle_group);
  for (Field f : p.fields())
    if (writes_field(p, f, extra, excluded)) {
      write_field(group, p, f, part, transfer);
      // SWIFT reads ICs by the singular names (SmoothingLength, InternalEnergy, Density):
      // a hard link under that name makes every file a valid SWIFT IC at no cost in space.
      const FieldInfo& fi = info(f);
      if (!fi.ic_name.empty() &&
          H5Lcreate_hard(group, std::string(fi.swift_name).c_str(), group,
                         std::string(fi.ic_name).c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
        throw std::runtime_error("HDF5: cannot link " + std::string(fi.ic_name));
    }
}

// The file access and transfer properties of a part: MPI-IO with collective transfers, or
// HDF5's defaults (one process, POSIX I/O).
struct Access {
  Handle file_access, transfer;
};
Access access_for(const FilePart& part) {
  Access a;
  a.file_access = detail::plist_handle(H5Pcreate(H5P_FILE_ACCESS));
  a.transfer = detail::plist_handle(H5Pcreate(H5P_DATASET_XFER));
  if (!part.collective) return a;
#ifdef H5_HAVE_PARALLEL
  if (H5Pset_fapl_mpio(a.file_access, MPI_COMM_WORLD, MPI_INFO_NULL) < 0 ||
      H5Pset_dxpl_mpio(a.transfer, H5FD_MPIO_COLLECTIVE) < 0)
    throw std::runtime_error("HDF5: cannot set up MPI-IO");
  return a;
#else
  throw std::logic_error("write_snapshot_part: collective writes need the MPI build of HDF5");
#endif
}

}  // namespace

bool collective_writes_available() {
#ifdef H5_HAVE_PARALLEL
  return true;
#else
  return false;
#endif
}

FilePart whole_file(const Particles& p) {
  FilePart part;
  part.total_rows = part.largest_share = p.size();
  for (Field f : p.fields())
    if (info(f).kind == FieldKind::pool) {
      auto& pool = part.pools[static_cast<std::size_t>(f)];
      pool.total = pool.largest = p.pool(f).size();
    }
  return part;
}

Particles written_fields(const Particles& particles, const std::vector<Field>& excluded) {
  Particles out = particles;
  for (Field f : particles.fields())
    if (!writes_field(particles, f, {}, excluded)) out.release(f);
  return out;
}

std::string snapshot_to_bytes(const Snapshot& snapshot, const std::vector<Field>& extra,
                              const std::vector<Field>& excluded) {
  // The "core" driver keeps the file in memory; without a backing store nothing touches disk.
  Handle fapl = detail::plist_handle(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fapl_core(fapl, 1 << 20, 0);
  Handle file = detail::file_handle(H5Fcreate("memory.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl));
  if (!file.valid()) throw std::runtime_error("HDF5: cannot create an in-memory file");
  write_contents(file, snapshot, whole_file(snapshot.particles), H5P_DEFAULT, extra, excluded);
  H5Fflush(file, H5F_SCOPE_GLOBAL);
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);
  if (size <= 0) throw std::runtime_error("HDF5: cannot take the in-memory file image");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  H5Fget_file_image(file, bytes.data(), bytes.size());
  return bytes;
}

std::uint64_t dataset_bytes(const Particles& p, const std::vector<Field>& extra,
                            const std::vector<Field>& excluded) {
  std::uint64_t bytes = 0;
  for (Field f : p.fields()) {
    if (!writes_field(p, f, extra, excluded)) continue;
    const FieldKind k = info(f).kind;
    const std::uint64_t values = k == FieldKind::pool      ? p.pool(f).size()
                                 : k == FieldKind::integer ? p.size()
                                                           : p.size() * component_count(k);
    bytes += 8u * values;  // doubles and int64 (MaterialIDs are int32: an upper estimate)
  }
  return bytes;
}

std::uint64_t estimated_file_bytes_for(std::uint64_t datasets) {
  return datasets + datasets / 50 + 65'536;
}

std::uint64_t estimated_file_bytes(const Particles& p, const std::vector<Field>& extra,
                                   const std::vector<Field>& excluded) {
  return estimated_file_bytes_for(dataset_bytes(p, extra, excluded));
}

void write_snapshot_part(const std::string& file_path, const std::string& name,
                         const Snapshot& local, const FilePart& part,
                         const std::vector<Field>& extra, const std::vector<Field>& excluded) {
  const Access access = access_for(part);
  Handle file = detail::file_handle(
      H5Fcreate(file_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.file_access));
  if (!file.valid()) throw InputError(name, "cannot create the HDF5 file");
  try {
    write_contents(file, local, part, access.transfer, extra, excluded);
  } catch (const std::runtime_error& e) {
    throw InputError(name, std::string(e.what()) + " (" + std::strerror(errno) + ")");
  }
  if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
    throw InputError(name, std::string("write failed (") + std::strerror(errno) + ")");
}

void write_snapshot(const std::string& path, const Snapshot& snapshot,
                    const std::vector<Field>& extra, const std::vector<Field>& excluded) {
  if (is_stream(path)) {
    write_standard_output(snapshot_to_bytes(snapshot, extra, excluded));
    return;
  }
  AtomicOutput out(path);
  // The file's size is known before it is written: a disk that cannot hold it is said so now
  // (HDF5 reports a full disk as a failed dataset write, then crashes at exit; issue 25).
  require_space(out.temporary_path(), estimated_file_bytes(snapshot.particles, extra, excluded),
                path);
  write_snapshot_part(out.temporary_path(), path, snapshot, whole_file(snapshot.particles), extra,
                      excluded);
  out.commit();
}

}  // namespace sph::io
