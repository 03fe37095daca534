#include "sph/io/snapshot.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/io/hdf5_handle.hpp"
#include "sph/io/streams.hpp"

namespace sph::io {
using detail::Handle;

namespace {

const char* const particle_group = "/PartType0";  // SWIFT's gas particles

// ---- reading helpers ------------------------------------------------------------------

struct FileUnits {
  double mass = units::si_mass_in_cgs, length = units::si_length_in_cgs,
         time = units::si_time_in_cgs, temperature = units::si_temperature_in_cgs;
  // Factor taking a value in the file's units to SI.
  double to_si(const Dimension& d) const {
    return std::pow(mass / units::si_mass_in_cgs, d.mass) *
           std::pow(length / units::si_length_in_cgs, d.length) *
           std::pow(time / units::si_time_in_cgs, d.time) *
           std::pow(temperature / units::si_temperature_in_cgs, d.temperature);
  }
};

bool has_link(hid_t loc, const char* name) {
  return H5Lexists(loc, name, H5P_DEFAULT) > 0;
}

// The group at `path` (say "/Header"), or InputError: a damaged file can list a link whose
// object cannot be opened, and every call on the invalid handle would fail (or, for an
// object's attribute count, read garbage: the fuzzer found a loop over 10^18 attributes).
Handle open_group(hid_t file, const char* path, const std::string& name) {
  Handle g = detail::group_handle(H5Gopen2(file, path, H5P_DEFAULT));
  if (!g.valid())
    throw InputError(name,
                     std::string("/") + path + " cannot be opened as a group (damaged file?)");
  return g;
}

// Whether a file's numeric type is an ordinary one: IEEE binary32/64, or an integer of 1-8
// bytes using all its bits, in either byte order. HDF5 1.10 converts anything else bit by bit
// (H5T__bit_get_d), and a damaged type message there overruns its stack (a fuzzed snapshot
// aborted with "stack smashing detected"): such a type is refused before any read.
bool ordinary_numeric_type(hid_t type) {
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      for (hid_t ieee : {H5T_IEEE_F32LE, H5T_IEEE_F32BE, H5T_IEEE_F64LE, H5T_IEEE_F64BE})
        if (H5Tequal(type, ieee) > 0) return true;
      return false;
    case H5T_INTEGER: {
      const std::size_t size = H5Tget_size(type);
      return (size == 1 || size == 2 || size == 4 || size == 8) &&
             H5Tget_precision(type) == 8 * size && H5Tget_offset(type) == 0;
    }
    default:
      return false;
  }
}

/// The class of a dataset's type; InputError unless it is an ordinary number type.
H5T_class_t require_numeric_type(hid_t type, const std::string& name, const std::string& where) {
  const H5T_class_t cls = H5Tget_class(type);
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw InputError(name, where + " is not numeric");
  if (!ordinary_numeric_type(type))
    throw InputError(name, where +
                               " has an unusual number type (not IEEE binary32/64 or a "
                               "whole-byte integer; damaged file?)");
  return cls;
}

bool read_double_attribute(hid_t loc, const char* name, std::vector<double>& out) {
  if (H5Aexists(loc, name) <= 0) return false;
  Handle attr = detail::attribute_handle(H5Aopen(loc, name, H5P_DEFAULT));
  Handle type = detail::type_handle(H5Aget_type(attr));
  if (!ordinary_numeric_type(type)) return false;
  Handle space = detail::dataspace_handle(H5Aget_space(attr));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  out.assign(static_cast<std::size_t>(std::max<hssize_t>(n, 0)), 0.0);
  return !out.empty() && H5Aread(attr, H5T_NATIVE_DOUBLE, out.data()) >= 0;
}

std::string read_string_attribute(hid_t attr) {
  Handle type = detail::type_handle(H5Aget_type(attr));
  if (H5Tget_class(type) != H5T_STRING) return {};
  if (H5Tis_variable_str(type) > 0) {
    Handle mem = detail::type_handle(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem, H5T_VARIABLE);
    char* value = nullptr;
    if (H5Aread(attr, mem, &value) < 0 || value == nullptr) return {};
    std::string out(value);
    H5free_memory(value);
    return out;
  }
  const std::size_t size = H5Tget_size(type);
  std::string buffer(size, '\0');
  if (H5Aread(attr, type, buffer.data()) < 0) return {};
  buffer.resize(std::strlen(buffer.c_str()));
  return buffer;
}

FileUnits read_units(hid_t file, const std::string& name) {
  FileUnits u;
  if (!has_link(file, "Units")) return u;  // no /Units: the file is taken to be SI
  Handle g = open_group(file, "Units", name);
  struct Entry {
    const char* attr;
    double* target;
  } entries[] = {{"Unit mass in cgs (U_M)", &u.mass},
                 {"Unit length in cgs (U_L)", &u.length},
                 {"Unit time in cgs (U_t)", &u.time},
                 {"Unit temperature in cgs (U_T)", &u.temperature}};
  for (const auto& e : entries) {
    std::vector<double> v;
    if (!read_double_attribute(g, e.attr, v))
      throw InputError(name, std::string("/Units lacks the attribute '") + e.attr + "'");
    if (!(v[0] > 0) || !std::isfinite(v[0]))
      throw InputError(name, std::string("/Units attribute '") + e.attr +
                                 "' is not a positive number (" + std::to_string(v[0]) + ")");
    *e.target = v[0];
  }
  return u;
}

std::string dataset_path(const std::string& dataset) {
  return std::string(particle_group) + "/" + dataset;
}

// A particle dataset opened for reading, with its shape. InputError naming `where` in file
// `name` if it is not a dataset.
struct OpenDataset {
  Handle dataset;
  int rank = 0;
  std::array<hsize_t, H5S_MAX_RANK> dims{};
};
OpenDataset open_dataset(hid_t group, const std::string& dataset_name, const std::string& where,
                         const std::string& name) {
  OpenDataset d{detail::dataset_handle(H5Dopen2(group, dataset_name.c_str(), H5P_DEFAULT))};
  if (!d.dataset.valid()) throw InputError(name, where + " cannot be opened as a dataset");
  Handle space = detail::dataspace_handle(H5Dget_space(d.dataset));
  d.rank = H5Sget_simple_extent_ndims(space);
  if (d.rank > 0) H5Sget_simple_extent_dims(space, d.dims.data(), nullptr);
  return d;
}

// Read one field from `group` if a dataset of either SWIFT name is there; checks the shape.
// Rows [first, first + count) of the file's N: the share of ReadOptions (all by default).
struct Rows {
  std::size_t index = 0, count = 1;
  std::pair<hsize_t, hsize_t> of(hsize_t n) const {
    const hsize_t lo = n * index / count, hi = n * (index + 1) / count;
    return {lo, hi - lo};
  }
};

bool read_field(hid_t group, Field f, Particles& p, std::size_t& n, bool& n_known,
                const FileUnits& units, const std::string& name, const Rows& rows = {}) {
  const FieldInfo& fi = info(f);
  std::string dataset_name(fi.swift_name);
  if (!has_link(group, dataset_name.c_str())) {
    if (fi.ic_name.empty() || !has_link(group, std::string(fi.ic_name).c_str())) return false;
    dataset_name = fi.ic_name;
  }
  const std::string where = dataset_path(dataset_name);
  const OpenDataset opened = open_dataset(group, dataset_name, where, name);
  const Handle& dataset = opened.dataset;
  const int rank = opened.rank;
  const hsize_t* dims = opened.dims.data();
  const int comps = component_count(fi.kind);
  const bool vector = comps > 1;
  const bool shape_ok = vector ? (rank == 2 && dims[1] == static_cast<hsize_t>(comps))
                               : (rank == 1 || (rank == 2 && dims[1] == 1));
  if (!shape_ok) {
    std::ostringstream shape;
    shape << '(';
    for (int k = 0; k < rank; ++k) shape << (k ? ", " : "") << dims[k];
    shape << (rank == 1 ? ",)" : ")");
    throw InputError(name, where + " has shape " + shape.str() + ", expected " +
                               (vector ? "(N, " + std::to_string(comps) + ")" : "(N,)"));
  }
  Handle type = detail::type_handle(H5Dget_type(dataset));
  const H5T_class_t cls = require_numeric_type(type, name, where);
  // This share's rows of the file's; the file and memory selections of every read below.
  // (Not a structured binding: clang 14 cannot capture one in the lambda below.)
  const std::pair<hsize_t, hsize_t> range = rows.of(dims[0]);
  const hsize_t first_row = range.first, count = range.second;
  Handle file_space = detail::dataspace_handle(H5Dget_space(dataset));
  const hsize_t width = rank == 2 ? dims[1] : 1;
  const hsize_t start[2] = {first_row, 0}, extent[2] = {count, width};
  const hsize_t memory_dims[1] = {count * width};
  Handle memory_space = detail::dataspace_handle(H5Screate_simple(1, memory_dims, nullptr));
  if (H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, extent, nullptr) < 0)
    throw InputError(name, where + " cannot be read");
  auto read = [&](hid_t memory_type, void* out) {
    if (count == 0) return herr_t{0};
    return H5Dread(dataset, memory_type, memory_space, file_space, H5P_DEFAULT, out);
  };
  if (!n_known) {
    n = count;
    n_known = true;
    p.resize(n);
  } else if (count != n) {
    throw InputError(name, where + " has " + std::to_string(dims[0]) + " entries, expected " +
                               std::to_string(n) + " (one per particle)");
  }
  p.require(f);
  herr_t status = 0;
  if (fi.kind == FieldKind::integer && cls == H5T_FLOAT) {
    // HDF5 would truncate 101.7 to 101: a float dataset of IDs is read only if every entry is
    // a whole number (issue 25, item 9).
    std::vector<double> buffer(count);
    status = read(H5T_NATIVE_DOUBLE, buffer.data());
    const auto v = p.integer(f);
    for (std::size_t i = 0; i < count && status >= 0; ++i) {
      if (!(std::abs(buffer[i]) < 9.0e15) || std::trunc(buffer[i]) != buffer[i]) {
        std::ostringstream m;
        m.precision(17);
        m << where << " entry " << first_row + i << " is " << buffer[i] << ", not a whole number";
        throw InputError(name, m.str());
      }
      v[i] = static_cast<std::int64_t>(buffer[i]);
    }
  } else if (fi.kind == FieldKind::integer) {
    status = read(H5T_NATIVE_INT64, p.integer(f).data());
  } else if (vector) {
    const auto w = static_cast<std::size_t>(comps);
    std::vector<double> buffer(w * count);
    status = read(H5T_NATIVE_DOUBLE, buffer.data());
    for (int c = 0; c < comps; ++c) {
      const auto v = p.component(f, c);
      for (std::size_t i = 0; i < count; ++i) v[i] = buffer[w * i + static_cast<std::size_t>(c)];
    }
  } else {
    status = read(H5T_NATIVE_DOUBLE, p.real(f).data());
  }
  if (status < 0) throw InputError(name, where + " cannot be read");
  const double factor = units.to_si(fi.dimension);
  if (factor != 1.0 && fi.kind != FieldKind::integer)
    for (int c = 0; c < comps; ++c)
      for (double& x : p.component(f, c)) x *= factor;
  return true;
}

/// ", ID 4": particle i's ID in messages, where the particles have IDs.
std::string id_suffix(const Particles& p, std::size_t i) {
  return p.has(Field::particle_id) ? ", ID " + std::to_string(p.integer(Field::particle_id)[i])
                                   : "";
}
/// "entry 3 (ID 4)": particle i in a message about a per-particle dataset.
std::string particle_entry(const Particles& p, std::size_t i) {
  const std::string id = id_suffix(p, i);
  return "entry " + std::to_string(i) + (id.empty() ? "" : " (" + id.substr(2) + ")");
}

// Read pool field f if its dataset is there: (M,), any M, or SWIFT example scripts' (N, K),
// row i holding particle i's thresholds (then flattened; `row_width` = K, else 0).
bool read_pool(hid_t group, Field f, Particles& p, std::size_t n, hsize_t& row_width,
               const FileUnits& units, const std::string& name,
               std::optional<std::pair<hsize_t, hsize_t>> entries = std::nullopt) {
  const FieldInfo& fi = info(f);
  const std::string dataset_name(fi.swift_name);
  row_width = 0;
  if (!has_link(group, dataset_name.c_str())) return false;
  const std::string where = dataset_path(dataset_name);
  const OpenDataset opened = open_dataset(group, dataset_name, where, name);
  const Handle& dataset = opened.dataset;
  const int rank = opened.rank;
  const hsize_t* dims = opened.dims.data();
  if (rank != 1 && !(rank == 2 && dims[0] == n)) {
    std::ostringstream shape;
    shape << '(';
    for (int k = 0; k < rank; ++k) shape << (k ? ", " : "") << dims[k];
    shape << (rank == 1 ? ",)" : ")");
    throw InputError(name, where + " has shape " + shape.str() +
                               ", expected (M,) or (N, K) with N = " + std::to_string(n) +
                               " particles");
  }
  Handle type = detail::type_handle(H5Dget_type(dataset));
  require_numeric_type(type, name, where);
  if (rank == 2) row_width = dims[1];
  std::vector<double> values;
  if (entries) {  // a share's entries of a 1D pool, [lo, hi) clamped to the dataset
    const hsize_t lo = std::min<hsize_t>(entries->first, dims[0]);
    const hsize_t hi = std::clamp<hsize_t>(entries->second, lo, dims[0]);
    values.resize(hi - lo);
    Handle file_space = detail::dataspace_handle(H5Dget_space(dataset));
    const hsize_t start[1] = {lo}, count[1] = {hi - lo};
    Handle memory_space = detail::dataspace_handle(H5Screate_simple(1, count, nullptr));
    if (!values.empty() &&
        (H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
         H5Dread(dataset, H5T_NATIVE_DOUBLE, memory_space, file_space, H5P_DEFAULT, values.data()) <
             0))
      throw InputError(name, where + " cannot be read");
  } else {
    values.resize(rank == 2 ? dims[0] * dims[1] : dims[0]);
    if (!values.empty() &&
        H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      throw InputError(name, where + " cannot be read");
  }
  const double factor = units.to_si(fi.dimension);
  if (factor != 1.0)
    for (double& x : values) x *= factor;
  p.assign_pool(f, std::move(values));  // requires the index fields too (zero if not read)
  return true;
}

// Each pool's index fields as the file gives them: a pool needs its count field; without its
// first field, first is i*K for an (N, K) pool, else the prefix sums of the counts (a ragged
// array in particle order) when they add up to the pool's length. Index fields without
// their pool are refused. `in_file` says which datasets the file had.
void complete_pools(Particles& p, const std::array<bool, field_count>& in_file,
                    const std::array<hsize_t, field_count>& row_width, const std::string& name) {
  for (const auto& fi : all_fields()) {
    if (fi.kind != FieldKind::pool) continue;
    const PoolIndex ix = pool_index_of(fi.field);
    const std::string pool = dataset_path(std::string(fi.swift_name));
    const std::string first = dataset_path(std::string(info(ix.first).swift_name));
    const std::string count = dataset_path(std::string(info(ix.count).swift_name));
    const bool has_first = in_file[index(ix.first)], has_count = in_file[index(ix.count)];
    if (!in_file[index(fi.field)]) {
      if (has_first || has_count)
        throw InputError(
            name, (has_count ? count : first) +
                      (has_count && has_first ? " and " + first + " need " : " needs ") + pool +
                      ", which is missing");
      continue;
    }
    if (!has_count) throw InputError(name, pool + " needs " + count + ", which is missing");
    if (has_first) continue;
    const auto counts = p.integer(ix.count);
    const auto firsts = p.integer(ix.first);
    const hsize_t width = row_width[index(fi.field)];
    std::int64_t sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (counts[i] < 0)
        throw InputError(name, count + " " + particle_entry(p, i) + " is negative (" +
                                   std::to_string(counts[i]) + ")");
      if (width > 0 && static_cast<std::uint64_t>(counts[i]) > width)
        throw InputError(name, count + " " + particle_entry(p, i) + " is " +
                                   std::to_string(counts[i]) + ", more than the " +
                                   std::to_string(width) + " columns of " + pool);
      firsts[i] = width > 0 ? static_cast<std::int64_t>(i * width) : sum;
      sum += counts[i];
    }
    const auto length = static_cast<std::int64_t>(p.pool(fi.field).size());
    if (width == 0 && sum != length)
      throw InputError(name, "without " + first + ", the entries of " + count +
                                 " must add up to the " + std::to_string(length) + " entries of " +
                                 pool + "; they add up to " + std::to_string(sum));
  }
}

/// /Parameters as (name, value) pairs in the file's order.
std::vector<std::pair<std::string, std::string>> read_parameter_group(hid_t file,
                                                                      const std::string& name) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!has_link(file, "Parameters")) return out;
  Handle params = open_group(file, "Parameters", name);
  H5O_info_t oinfo;
  if (H5Oget_info2(params, &oinfo, H5O_INFO_NUM_ATTRS) < 0)
    throw InputError(name, "/Parameters: its attributes cannot be listed (damaged file?)");
  for (hsize_t k = 0; k < oinfo.num_attrs; ++k) {
    Handle attr = detail::attribute_handle(
        H5Aopen_by_idx(params, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT));
    if (!attr.valid())
      attr = detail::attribute_handle(
          H5Aopen_by_idx(params, ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT));
    if (!attr.valid())
      throw InputError(name, "/Parameters: attribute " + std::to_string(k) + " of " +
                                 std::to_string(oinfo.num_attrs) +
                                 " cannot be opened (damaged file?)");
    const ssize_t len = H5Aget_name(attr, 0, nullptr);
    if (len < 0)
      throw InputError(name, "/Parameters: attribute " + std::to_string(k) +
                                 " has no readable name (damaged file?)");
    std::string key(static_cast<std::size_t>(len), '\0');
    H5Aget_name(attr, static_cast<std::size_t>(len) + 1, key.data());
    out.emplace_back(key, read_string_attribute(attr));
  }
  return out;
}

// Whether pool f can be read by share: 1D, with both its index datasets.
bool pool_readable_by_share(hid_t group, Field f, const std::string& name) {
  const PoolIndex ix = pool_index_of(f);
  if (!has_link(group, std::string(info(ix.first).swift_name).c_str()) ||
      !has_link(group, std::string(info(ix.count).swift_name).c_str()))
    return false;
  const std::string dataset(info(f).swift_name);
  return open_dataset(group, dataset, dataset_path(dataset), name).rank == 1;
}

// The entries [lo, hi) of a pool that a share's particles address (empty: none). Bad
// indices are left for validate_pool to name (the range is clamped to the dataset).
std::pair<hsize_t, hsize_t> share_entries(const Particles& p, const PoolIndex& ix) {
  const auto first = p.integer(ix.first), count = p.integer(ix.count);
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (count[i] <= 0) continue;
    lo = std::min(lo, first[i]);
    hi = std::max(hi, first[i] + count[i]);
  }
  if (hi <= 0 || lo >= hi) return {0, 0};
  return {static_cast<hsize_t>(std::max<std::int64_t>(lo, 0)), static_cast<hsize_t>(hi)};
}

Snapshot read_contents(hid_t file, const std::string& name, const ReadOptions& options) {
  Snapshot s;
  const FileUnits units = read_units(file, name);
  if (has_link(file, "Header")) {
    Handle header = open_group(file, "Header", name);
    std::vector<double> v;
    if (read_double_attribute(header, "Time", v)) s.header.time = v[0] * units.to_si({0, 0, 1, 0});
    if (read_double_attribute(header, "BoxSize", v)) {
      const double f = units.to_si({0, 1, 0, 0});
      for (int c = 0; c < 3; ++c) s.header.box_size[c] = (v.size() >= 3 ? v[c] : v[0]) * f;
    }
    if (read_double_attribute(header, "Dimension", v)) {
      s.header.dimension = static_cast<int>(v[0]);
      s.header.dimension_in_file = true;
    }
    if (read_double_attribute(header, "NumPart_Total", v) && v.size() > 1)
      for (std::size_t t = 1; t < v.size(); ++t)
        if (v[t] != 0)
          throw InputError(name, "/Header NumPart_Total lists particles of type " +
                                     std::to_string(t) +
                                     "; only gas particles (PartType0) are supported");
  }
  if (has_link(file, "RuntimePars")) {
    Handle rp = open_group(file, "RuntimePars", name);
    std::vector<double> v;
    if (read_double_attribute(rp, "PeriodicBoundariesOn", v)) s.header.periodic = v[0] != 0;
  }
  s.parameters = read_parameter_group(file, name);
  if (!has_link(file, "PartType0"))
    throw InputError(name, "no particle group /PartType0 (not a SWIFT snapshot or IC file?)");
  Handle group = open_group(file, particle_group, name);
  std::size_t n = 0;
  bool n_known = false;
  // A share of the rows. A pool is read by share when its entries are addressed by both
  // index datasets and it is 1D (as this toolchain and SWIFT write it): the share's entries
  // are then the range its first indices and counts span (contiguous in particle order). In
  // other layouts ((N, K), first indices implied) the whole file is read, then narrowed.
  Rows rows{options.share_index, options.share_count};
  for (const auto& fi : all_fields())
    if (fi.kind == FieldKind::pool && has_link(group, std::string(fi.swift_name).c_str()) &&
        !pool_readable_by_share(group, fi.field, name))
      rows = Rows{};
  const bool by_share = rows.count > 1;
  // Coordinates first: they fix N.
  if (!read_field(group, Field::position, s.particles, n, n_known, units, name, rows))
    throw InputError(name, "required dataset /PartType0/Coordinates is missing");
  std::array<bool, field_count> in_file{};
  std::array<hsize_t, field_count> row_width{};
  in_file[index(Field::position)] = true;
  for (const auto& fi : all_fields()) {
    if (fi.field == Field::position) continue;
    if (fi.kind == FieldKind::pool) continue;  // after their index fields, below
    const bool got = read_field(group, fi.field, s.particles, n, n_known, units, name, rows);
    in_file[index(fi.field)] = got;
    if (!got && std::find(options.required.begin(), options.required.end(), fi.field) !=
                    options.required.end()) {
      std::string names = "/PartType0/" + std::string(fi.swift_name);
      if (!fi.ic_name.empty()) names += " (or " + std::string(fi.ic_name) + ")";
      throw InputError(name, "required dataset " + names + " is missing");
    }
  }
  for (const auto& fi : all_fields()) {
    if (fi.kind != FieldKind::pool) continue;
    const PoolIndex ix = pool_index_of(fi.field);
    std::optional<std::pair<hsize_t, hsize_t>> entries;
    if (by_share && in_file[index(ix.first)] && in_file[index(ix.count)])
      entries = share_entries(s.particles, ix);
    const bool got = read_pool(group, fi.field, s.particles, n, row_width[index(fi.field)], units,
                               name, entries);
    in_file[index(fi.field)] = got;
    if (got && entries) {  // the share's first indices count from its first entry
      const auto first = s.particles.integer(ix.first);
      const auto count = s.particles.integer(ix.count);
      for (std::size_t i = 0; i < first.size(); ++i)  // (a particle without entries: 0)
        first[i] = count[i] > 0 ? first[i] - static_cast<std::int64_t>(entries->first) : 0;
    }
  }
  complete_pools(s.particles, in_file, row_width, name);
  if (options.validate) validate_particles(s.particles, name);
  if (options.share_count > 1 && rows.count == 1) {  // read whole (a pool): narrowed here
    const Rows share{options.share_index, options.share_count};
    const auto [first, count] = share.of(s.particles.size());
    std::vector<std::uint8_t> keep(s.particles.size(), 0);
    std::fill_n(keep.begin() + static_cast<std::ptrdiff_t>(first), count, 1);
    s.particles.select(keep);
  }
  if (options.check) options.check(s.particles, name);
  return s;
}

void check_signature(const std::string& bytes, const std::string& name) {
  // The HDF5 superblock signature sits at offset 0, 512, 1024, 2048, ... (HDF5 file format
  // specification, section II.A).
  static const char signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::size_t offset = 0; offset + 8 <= bytes.size(); offset = offset ? 2 * offset : 512)
    if (std::memcmp(bytes.data() + offset, signature, 8) == 0) return;
  throw InputError(name, bytes.empty() ? "is empty, not an HDF5 file" : "is not an HDF5 file");
}

// A pool's index fields and its referenced entries: counts >= 0, first >= 0, every particle's
// entries inside the pool, finite, >= 0 and ascending (entries no particle refers to, such as
// an (N, K) file's padding or a dropped particle's, are not looked at).
void validate_pool(const Particles& p, Field f, const std::string& where) {
  const PoolIndex ix = pool_index_of(f);
  const std::string pool = dataset_path(std::string(info(f).swift_name));
  const std::string first_name = dataset_path(std::string(info(ix.first).swift_name));
  const std::string count_name = dataset_path(std::string(info(ix.count).swift_name));
  for (Field g : {ix.first, ix.count})
    if (!p.has(g))
      throw InputError(where, pool + " needs " + dataset_path(std::string(info(g).swift_name)) +
                                  ", which is missing");
  const auto first = p.integer(ix.first), count = p.integer(ix.count);
  const auto values = p.pool(f);
  const auto length = static_cast<std::int64_t>(values.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto bad_index = [&](const std::string& dataset, const std::string& what) {
      throw InputError(where, dataset + " " + particle_entry(p, i) + " " + what);
    };
    if (count[i] < 0) bad_index(count_name, "is negative (" + std::to_string(count[i]) + ")");
    if (first[i] < 0) bad_index(first_name, "is negative (" + std::to_string(first[i]) + ")");
    if (first[i] > length || count[i] > length - first[i])
      bad_index(first_name, "is " + std::to_string(first[i]) + " with " + std::to_string(count[i]) +
                                " flaws (" + count_name + "): beyond the " +
                                std::to_string(length) + " entries of " + pool);
    for (std::int64_t k = 0; k < count[i]; ++k) {
      const auto j = static_cast<std::size_t>(first[i] + k);
      const double v = values[j];
      auto bad = [&](const std::string& what) {
        throw InputError(where, pool + " entry " + std::to_string(j) + " (flaw " +
                                    std::to_string(k) + " of particle " + std::to_string(i) +
                                    id_suffix(p, i) + ") " + what);
      };
      if (!std::isfinite(v)) bad("is not finite (" + format_number(v, 17) + ")");
      if (v < 0) bad("is negative (" + format_number(v, 17) + ")");
      if (k > 0 && v < values[j - 1])
        bad("is " + format_number(v, 17) + ", below the particle's previous flaw (" +
            format_number(values[j - 1], 17) + "): each particle's thresholds must ascend");
    }
  }
}
}  // namespace

void validate_particles(const Particles& p, const std::string& where) {
  const std::size_t n = p.size();
  auto bad_value = [&](Field f, std::size_t i, double value, const char* what) {
    std::ostringstream m;
    m.precision(17);
    m << "/PartType0/" << info(f).swift_name << " entry " << i << " " << what << " (" << value
      << ")";
    throw InputError(where, m.str());
  };
  for (Field f : p.fields()) {
    const FieldInfo& fi = info(f);
    if (fi.kind == FieldKind::integer) continue;
    for (int c = 0; c < component_count(fi.kind); ++c) {
      const auto values = p.component(f, c);
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(values[i])) bad_value(f, i, values[i], "is not finite");
    }
  }
  auto positive = [&](Field f) {
    if (!p.has(f)) return;
    const auto v = p.real(f);
    for (std::size_t i = 0; i < n; ++i)
      if (!(v[i] > 0)) bad_value(f, i, v[i], "is not positive");
  };
  positive(Field::mass);
  positive(Field::smoothing_length);
  // The sign of u is the materials' to judge (eos::check_material_ids): Tillotson takes u < 0.
  if (p.has(Field::density)) {
    const auto rho = p.real(Field::density);
    for (std::size_t i = 0; i < n; ++i)
      if (rho[i] < 0) bad_value(Field::density, i, rho[i], "is negative");
  }
  for (Field f : p.fields())
    if (info(f).kind == FieldKind::pool) validate_pool(p, f, where);
  if (p.has(Field::particle_id)) {
    const auto ids = p.integer(Field::particle_id);
    std::vector<std::int64_t> sorted(ids.begin(), ids.end());
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end()) {
      const auto first = std::find(ids.begin(), ids.end(), *dup);
      const auto second = std::find(first + 1, ids.end(), *dup);
      throw InputError(where, "/PartType0/ParticleIDs: duplicate ID " + std::to_string(*dup) +
                                  " at entries " + std::to_string(first - ids.begin()) + " and " +
                                  std::to_string(second - ids.begin()));
    }
  }
}

Snapshot snapshot_from_bytes(const std::string& bytes, const std::string& name,
                             const ReadOptions& options) {
  check_signature(bytes, name);
  // DONT_COPY|DONT_RELEASE: HDF5 reads straight from `bytes`, which outlives the file.
  Handle file = detail::file_handle(
      H5LTopen_file_image(const_cast<char*>(bytes.data()), bytes.size(),
                          H5LT_FILE_IMAGE_DONT_COPY | H5LT_FILE_IMAGE_DONT_RELEASE));
  if (!file.valid()) throw InputError(name, "is not a readable HDF5 file (truncated?)");
  return read_contents(file, name, options);
}

namespace {
/// Open an existing HDF5 file for reading, or InputError saying what it is instead.
Handle open_for_reading(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a file");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) {
    const std::string head = read_file(path).substr(0, 8);
    throw InputError(path, head.empty() ? "is empty, not an HDF5 file" : "is not an HDF5 file");
  }
  Handle file = detail::file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw InputError(path, "cannot be opened as HDF5 (truncated or damaged?)");
  return file;
}
}  // namespace

Snapshot read_snapshot(const std::string& path, const ReadOptions& options) {
  if (is_stream(path)) return snapshot_from_bytes(read_standard_input(), "-", options);
  Handle file = open_for_reading(path);
  return read_contents(file, path, options);
}

std::vector<std::pair<std::string, std::string>> read_parameters(const std::string& path) {
  Handle file = open_for_reading(path);
  return read_parameter_group(file, path);
}

kernels::KernelType run_kernel(const Snapshot& snapshot) {
  for (const auto& [key, value] : snapshot.parameters)
    if (key == "hydro:kernel")
      if (const auto k = kernels::find_kernel_type(value)) return *k;
  return kernels::KernelType::wendland_c2;
}

}  // namespace sph::io
