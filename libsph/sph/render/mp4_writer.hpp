#pragma once
// Frames to an H.264 (or, without libx264, MPEG-4 part 2) video in an MP4 container through
// FFmpeg's libraries (libavformat, libavcodec, libswscale: Debian's libav*-dev, which VTK's
// development package depends on). Written to a temporary file and renamed when finished.
#include <memory>
#include <string>

#include "sph/render/canvas.hpp"

namespace sph::render {

class Mp4Writer {
 public:
  /// All frames must have this size (add throws std::logic_error otherwise); odd sizes are
  /// padded with a white row or column (the encoder needs even ones).
  Mp4Writer(const std::string& path, int width, int height, int frames_per_second);
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  void add(const Canvas& frame);
  /// Flush the encoder, write the trailer and rename over the target.
  void finish();
  /// The encoder in use ("libx264" or "mpeg4").
  std::string encoder() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace sph::render
