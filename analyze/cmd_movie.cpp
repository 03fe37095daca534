// analyze movie RUNDIR... -o run.mp4|frames/: every snapshot of a run rendered as
// `analyze image` does, on one view and one colour range for all frames, as an MP4 or as
// PNG frames (frame_NNNN.png) in a folder.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "image_options.hpp"
#include "sph/analysis/run_files.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/core/error.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/render/figure.hpp"
#include "sph/render/mp4_writer.hpp"
#include "sph/render/sph_image.hpp"

namespace {

struct Options {
  std::vector<std::string> inputs;
  std::string output;
  int fps = 10;
  analyze::ImageArguments image;
};

bool is_mp4(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".mp4") == 0;
}

/// A frames folder: created if absent; refused if it holds frames of an earlier movie, so that
/// two movies never mix.
void prepare_frames_folder(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
    throw sph::InputError(folder, "is not a folder (give a folder for PNG frames, or NAME.mp4)");
  fs::create_directories(folder, ec);
  if (ec) throw sph::InputError(folder, "cannot create the folder: " + ec.message());
  for (const auto& entry : fs::directory_iterator(folder)) {
    const auto name = entry.path().filename().string();
    if (name.rfind("frame_", 0) == 0 && entry.path().extension() == ".png")
      throw sph::InputError(
          folder, "already holds frames (" + name + "); remove them or choose another folder");
  }
}

std::string frame_name(const std::string& folder, std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04zu.png", k);
  return (std::filesystem::path(folder) / name).string();
}

sph::app::Subcommand movie_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "movie", "a run's snapshots rendered on one view and colour range: MP4 or PNG frames");
  auto o = std::make_shared<Options>();
  cmd->add_option("inputs", o->inputs, "run folders and/or snapshot files, in order")->required();
  cmd->add_option("-o,--output", o->output, "NAME.mp4, or a folder for frame_NNNN.png")
      ->required()
      ->check(sph::app::not_standard_output());
  cmd->add_option("--fps", o->fps, "frames per second of the MP4")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  analyze::add_image_options(*cmd, o->image);
  cmd->callback([o] {
    const auto paths = sph::analysis::snapshot_paths(o->inputs);
    auto options = analyze::image_options(o->image);
    sph::io::ReadOptions read;
    read.required = sph::render::fields_needed(options);
    const bool mp4 = is_mp4(o->output);
    if (!mp4) prepare_frames_folder(o->output);
    if (mp4) {  // fail before rendering, not after
      const auto folder = std::filesystem::absolute(o->output).parent_path();
      if (!std::filesystem::is_directory(folder))
        throw sph::InputError(o->output, "output folder '" + folder.string() + "' does not exist");
    }
    // One view for all frames: the first snapshot's centre, the widest frame's width.
    if (!options.centre || !options.width) {
      double width = 0;
      sph::render::Vec3 centre{0, 0, 0};
      for (std::size_t k = 0; k < paths.size(); ++k) {
        const auto snap = sph::io::read_snapshot(paths[k], read);
        const auto view = sph::render::choose_view(snap.particles, options);
        if (k == 0) centre = view.centre;
        width = std::max(width, view.width);
      }
      if (!options.centre) options.centre = centre;
      if (!options.width) options.width = width;
    }
    // One colour range over all frames: --range, or a sample of every frame's pixels. The
    // maps are kept between the two uses while they fit in 1 GB; beyond, each frame is
    // rendered twice (once for the sample, once for the picture), so memory stays one frame.
    std::unique_ptr<sph::render::Mp4Writer> video;
    auto write_frame = [&](std::size_t k, const sph::render::RenderedMap& m,
                           const sph::render::ColourScale& scale) {
      const auto figure =
          sph::render::compose_figure(m.values, m.view.pixels_x, m.view.pixels_y, scale, m.text);
      if (mp4) {
        if (!video)
          video = std::make_unique<sph::render::Mp4Writer>(o->output, figure.width(),
                                                           figure.height(), o->fps);
        video->add(figure);
      } else {
        figure.write_png(frame_name(o->output, k));
      }
    };
    auto render = [&](std::size_t k) {
      return sph::render::render_map(sph::io::read_snapshot(paths[k], read), options, paths[k]);
    };
    const double pixels = static_cast<double>(options.pixels_x) *
                          (options.pixels_y > 0 ? options.pixels_y : options.pixels_x);
    const bool keep = static_cast<double>(paths.size()) * pixels * 8.0 <= 1e9;
    if (options.range) {
      const auto scale = sph::render::choose_scale({}, options);
      for (std::size_t k = 0; k < paths.size(); ++k) write_frame(k, render(k), scale);
    } else {
      std::vector<sph::render::RenderedMap> maps;
      std::vector<double> sample;
      for (std::size_t k = 0; k < paths.size(); ++k) {
        auto m = render(k);
        const std::size_t stride = std::max<std::size_t>(1, m.values.size() / 50000);
        for (std::size_t i = 0; i < m.values.size(); i += stride) sample.push_back(m.values[i]);
        if (keep) maps.push_back(std::move(m));
      }
      const auto scale = sph::render::choose_scale(sample, options);
      for (std::size_t k = 0; k < paths.size(); ++k) {
        if (keep)
          write_frame(k, maps[k], scale);
        else
          write_frame(k, render(k), scale);
      }
    }
    if (video) video->finish();
    std::fprintf(stderr, "analyze movie: %zu frame(s) to %s%s\n", paths.size(), o->output.c_str(),
                 video ? (" (" + video->encoder() + ")").c_str() : "");
  });
});

}  // namespace
