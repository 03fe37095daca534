#include "sph/analysis/vtk_xml_output.hpp"

#include <vtkErrorCode.h>
#include <vtkXMLWriter.h>

#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/disk_space.hpp"

namespace sph::analysis {

void write_vtk_xml(vtkXMLWriter& writer, const std::string& path) {
  io::AtomicOutput out(path);
  writer.SetFileName(out.temporary_path().c_str());
  writer.GlobalWarningDisplayOff();  // VTK's own pipeline report would drown the message
  const int written = writer.Write();
  writer.GlobalWarningDisplayOn();
  if (written != 1 || writer.GetErrorCode() != 0)
    throw InputError(path, std::string("VTK could not write the file (") +
                               vtkErrorCode::GetStringFromErrorCode(
                                   static_cast<unsigned long>(writer.GetErrorCode())) +
                               ")");
  io::require_tail(out.temporary_path(), "</VTKFile>", path);
  out.commit();
}

}  // namespace sph::analysis
