#pragma once
// `analyze image`: a quick-look PNG of one field for those without ParaView.
// Why not VTK's OpenGL rendering: Debian's VTK 9.1 renders through X11/GLX only
// (vtkXOpenGLRenderWindow; no OSMesa or EGL window is built), so off-screen rendering needs an
// X server (xvfb-run) that CI machines and batch nodes do not have. The picture is therefore
// made with VTK's imaging classes, which need no display: the particles' mass-weighted mean
// of the field along the line of sight (projection) or within |z - z_c| < h_i of the centre
// plane (slice) on a pixel grid, each particle spread over its smoothing length (at least a
// pixel), coloured through a vtkLookupTable (blue to red, log scale when the values are
// positive and span more than a factor 100) and written by vtkPNGWriter.
#include <string>

#include "sph/core/particles.hpp"

namespace sph::analysis {

struct ImageOptions {
  std::string field = "Densities";   ///< SWIFT name (or code name); vectors use |v|
  std::string projection = "xy";     ///< the image plane: xy, xz or yz
  bool slice = false;
  int width = 800;                   ///< pixels; height follows the aspect ratio
};

/// Render and write `png_path` atomically. InputError naming `where` if the field is absent.
void write_quicklook_png(const Particles& particles, const ImageOptions& options,
                         const std::string& png_path, const std::string& where);

}  // namespace sph::analysis
