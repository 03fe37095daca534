#pragma once
// Reading VTK output back through VTK's own readers (vtkXMLUnstructuredGridReader,
// vtkXMLDataParser for .pvd), so that tests check what ParaView will see.
#include <map>
#include <string>
#include <vector>

#include "sph/analysis/vtk_export.hpp"

namespace sph::analysis {

struct VtkArray {
  int components = 1;
  std::vector<double> values;  ///< point-major: values[i * components + c]
  bool integer = false;        ///< stored as an integer VTK type
};

struct VtkPoints {
  std::size_t points = 0;
  std::size_t vertex_cells = 0;       ///< cells of type VTK_VERTEX
  std::vector<double> positions;      ///< x0 y0 z0 x1 ...
  std::map<std::string, VtkArray> point_data;
};

/// Read a .vtu file; InputError naming the file if VTK cannot read it.
VtkPoints read_vtu(const std::string& path);
/// Read a .pvd collection's DataSet entries.
std::vector<PvdEntry> read_pvd(const std::string& path);

}  // namespace sph::analysis
