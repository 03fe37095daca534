#pragma once
// Every VTK XML file the analysis writes (.vtu, .vtp) goes through here: written under a
// temporary name and renamed only when complete. VTK's Write() reports success on a full disk
// and leaves a truncated file (issue 25, item 2), so the writer's error code and the file's
// closing tag are checked before the rename.
#include <string>

class vtkXMLWriter;

namespace sph::analysis {

/// Write with `writer` (input and format already set) to `path` atomically; InputError(path)
/// with VTK's error on failure, the earlier file at `path` kept.
void write_vtk_xml(vtkXMLWriter& writer, const std::string& path);

}  // namespace sph::analysis
