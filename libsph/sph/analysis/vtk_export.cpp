#include "sph/analysis/vtk_export.hpp"

#include <unistd.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "sph/analysis/vtk_xml_output.hpp"
#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"

namespace sph::analysis {

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void write_vtu(const io::Snapshot& snapshot, const std::string& path) {
  const Particles& p = snapshot.particles;
  const auto n = static_cast<vtkIdType>(p.size());

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  if (p.has(Field::position)) {
    const auto x = p.vec(Field::position);
    auto* dst = static_cast<double*>(points->GetVoidPointer(0));
    for (vtkIdType i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) dst[3 * i + c] = x[c][static_cast<std::size_t>(i)];
  }

  // One vertex cell per point: without cells ParaView shows nothing in most representations
  // (a known complaint, VALIDATION.md "particle files that ParaView does not render").
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  for (vtkIdType i = 0; i <= n; ++i) offsets->SetValue(i, i);
  for (vtkIdType i = 0; i < n; ++i) connectivity->SetValue(i, i);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(n);
  types->FillValue(VTK_VERTEX);

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(types, cells);

  for (Field f : p.fields()) {
    if (f == Field::position) continue;
    const FieldInfo& fi = info(f);
    // A pool (the flaw thresholds) is not one value per particle: no point data. Its index
    // fields (NumFlaws, FirstFlawIndices) are ordinary integer point data.
    if (fi.kind == FieldKind::pool) continue;
    const std::string name(fi.swift_name);
    if (fi.kind == FieldKind::integer) {
      vtkNew<vtkTypeInt64Array> a;
      a->SetName(name.c_str());
      a->SetNumberOfValues(n);
      const auto src = p.integer(f);
      for (vtkIdType i = 0; i < n; ++i) a->SetValue(i, src[static_cast<std::size_t>(i)]);
      grid->GetPointData()->AddArray(a);
    } else {
      // Vectors as 3 components; symmetric tensors as ParaView's 6 (xx, yy, zz, xy, yz, xz).
      const int nc = component_count(fi.kind);
      constexpr int paraview_order[6] = {0, 1, 2, 3, 5, 4};
      vtkNew<vtkDoubleArray> a;
      a->SetName(name.c_str());
      a->SetNumberOfComponents(nc);
      a->SetNumberOfTuples(n);
      double* dst = a->GetPointer(0);
      for (int c = 0; c < nc; ++c) {
        const auto v = p.component(f, nc == 6 ? paraview_order[c] : c);
        for (vtkIdType i = 0; i < n; ++i) dst[nc * i + c] = v[static_cast<std::size_t>(i)];
      }
      grid->GetPointData()->AddArray(a);
    }
  }
  // "TimeValue" field data is what ParaView shows as the time of a lone file.
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->SetNumberOfValues(1);
  time->SetValue(0, snapshot.header.time);
  grid->GetFieldData()->AddArray(time);

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary after <AppendedData>
  writer->SetCompressorTypeToZLib();
  writer->SetHeaderTypeToUInt64();  // arrays beyond 4 GiB
  write_vtk_xml(*writer, path);
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "  <Collection>\n";
  for (const auto& e : entries)
    s << "    <DataSet timestep=\"" << format_double(e.time) << "\" group=\"\" part=\"0\" file=\""
      << xml_escape(e.file) << "\"/>\n";
  s << "  </Collection>\n</VTKFile>\n";
  io::write_file_atomically(path, s.str());
}

namespace {
/// Write to `path` in the staging folder; errors name the file the user will see, `target`.
template <class Write>
void staged(const std::string& path, const std::string& target, Write&& write) {
  try {
    write(path);
  } catch (const InputError& e) {
    const std::string what = e.what();
    const std::string prefix = e.where() + ": ";
    throw InputError(target, what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
  }
}
}  // namespace

std::vector<PvdEntry> export_run(const std::vector<std::string>& snapshot_files,
                                 const std::string& pvd_path) {
  namespace fs = std::filesystem;
  const fs::path pvd(pvd_path);
  const fs::path folder = pvd.has_parent_path() ? pvd.parent_path() : fs::path(".");
  const std::string stem = pvd.stem().string();
  const int digits = snapshot_files.size() > 10000 ? 6 : 4;
  // Everything is written into a staging folder beside the target first and moved into place
  // only when every snapshot has been read and written (issue 25, item 10): a bad snapshot or
  // a full disk part-way leaves the earlier export as it was, not a mix of two.
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(pvd_path, "output folder '" + folder.string() + "' does not exist");
  const fs::path staging = folder / ("." + stem + ".vtk-staging-" + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  if (!fs::create_directory(staging, ec))
    throw InputError(pvd_path,
                     "cannot create the staging folder " + staging.string() + ": " + ec.message());
  struct Cleanup {
    fs::path path;
    ~Cleanup() {
      std::error_code e;
      fs::remove_all(path, e);
    }
  } cleanup{staging};
  std::vector<PvdEntry> entries;
  io::ReadOptions options;
  options.required = {Field::position};  // export whatever the file holds
  for (std::size_t k = 0; k < snapshot_files.size(); ++k) {
    const io::Snapshot snap = io::read_snapshot(snapshot_files[k], options);
    char index[32];
    std::snprintf(index, sizeof index, "%0*zu", digits, k);
    const std::string name = stem + "_" + index + ".vtu";
    staged((staging / name).string(), (folder / name).string(),
           [&](const std::string& path) { write_vtu(snap, path); });
    entries.push_back({snap.header.time, name});
  }
  staged((staging / pvd.filename()).string(), pvd_path,
         [&](const std::string& path) { write_pvd(path, entries); });
  // Into place: the .vtu files first, the .pvd that lists them last.
  for (const auto& e : entries) {
    fs::rename(staging / e.file, folder / e.file, ec);
    if (ec)
      throw InputError((folder / e.file).string(), "cannot be moved into place: " + ec.message());
  }
  fs::rename(staging / pvd.filename(), pvd, ec);
  if (ec) throw InputError(pvd_path, "cannot be moved into place: " + ec.message());
  return entries;
}

}  // namespace sph::analysis
