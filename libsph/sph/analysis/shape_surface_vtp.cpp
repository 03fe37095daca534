#include "sph/analysis/shape_surface_vtp.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include "sph/analysis/vtk_xml_output.hpp"
#include "sph/core/error.hpp"

namespace sph::analysis {

void write_surface_vtp(const std::string& path, const std::vector<ShapeSurface>& surfaces,
                       const std::vector<std::int64_t>& ids) {
  if (ids.size() != surfaces.size())
    throw InputError(path, "internal: " + std::to_string(surfaces.size()) + " surfaces for " +
                               std::to_string(ids.size()) + " remnant IDs");
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkTypeInt64Array> remnant;
  remnant->SetName("RemnantID");
  for (std::size_t k = 0; k < surfaces.size(); ++k) {
    const vtkIdType base = points->GetNumberOfPoints();
    for (const auto& p : surfaces[k].points) points->InsertNextPoint(p[0], p[1], p[2]);
    for (const auto& t : surfaces[k].triangles) {
      const vtkIdType cell[3] = {base + t[0], base + t[1], base + t[2]};
      polys->InsertNextCell(3, cell);
      remnant->InsertNextValue(ids[k]);
    }
  }
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  mesh->GetCellData()->AddArray(remnant);
  mesh->GetCellData()->SetActiveScalars("RemnantID");

  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(mesh);
  writer->SetDataModeToBinary();  // base64 inside the XML
  writer->SetCompressorTypeToZLib();
  writer->SetHeaderTypeToUInt64();
  write_vtk_xml(*writer, path);
}

}  // namespace sph::analysis
