#include "sph/analysis/vtk_read.hpp"

#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cstdlib>
#include <filesystem>

#include "sph/core/error.hpp"

namespace sph::analysis {

VtkPoints read_vtu(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "no such file");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  if (!reader->CanReadFile(path.c_str()))
    throw InputError(path, "is not a VTK XML UnstructuredGrid file");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!grid || reader->GetErrorCode() != 0) throw InputError(path, "VTK could not read the file");
  VtkPoints out;
  out.points = static_cast<std::size_t>(grid->GetNumberOfPoints());
  out.positions.resize(3 * out.points);
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i) {
    double x[3];
    grid->GetPoint(i, x);
    for (int c = 0; c < 3; ++c) out.positions[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)] = x[c];
  }
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
    if (grid->GetCellType(c) == VTK_VERTEX) ++out.vertex_cells;
  vtkPointData* pd = grid->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
    vtkDataArray* arr = pd->GetArray(a);
    if (!arr || !arr->GetName()) continue;
    VtkArray v;
    v.components = arr->GetNumberOfComponents();
    v.integer = arr->GetDataType() != VTK_DOUBLE && arr->GetDataType() != VTK_FLOAT;
    const auto tuples = arr->GetNumberOfTuples();
    v.values.resize(static_cast<std::size_t>(tuples * v.components));
    for (vtkIdType i = 0; i < tuples; ++i)
      for (int c = 0; c < v.components; ++c)
        v.values[static_cast<std::size_t>(i * v.components + c)] = arr->GetComponent(i, c);
    out.point_data[arr->GetName()] = std::move(v);
  }
  return out;
}

std::vector<PvdEntry> read_pvd(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "no such file");
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(path.c_str());
  if (parser->Parse() != 1) throw InputError(path, "is not an XML file");
  vtkXMLDataElement* root = parser->GetRootElement();
  if (!root || std::string(root->GetName()) != "VTKFile" || !root->GetAttribute("type") ||
      std::string(root->GetAttribute("type")) != "Collection")
    throw InputError(path, "is not a VTK Collection (.pvd) file");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  if (!collection) throw InputError(path, "has no <Collection>");
  std::vector<PvdEntry> out;
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* e = collection->GetNestedElement(k);
    if (std::string(e->GetName()) != "DataSet") continue;
    PvdEntry entry;
    const char* t = e->GetAttribute("timestep");
    const char* f = e->GetAttribute("file");
    if (!t || !f) throw InputError(path, "DataSet without timestep or file");
    entry.time = std::strtod(t, nullptr);
    entry.file = f;
    out.push_back(entry);
  }
  return out;
}

}  // namespace sph::analysis
