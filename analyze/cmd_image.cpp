// analyze image SNAP -o snap.png: the snapshot's SPH field rendered to pixels with the run's
// kernel, as a figure with colour bar, scale bar and time (sph/render/sph_image.hpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "image_options.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/render/figure.hpp"
#include "sph/render/sph_image.hpp"

namespace {

struct Options {
  std::string input, output;
  analyze::ImageArguments image;
};

sph::app::Subcommand image_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "image", "SPH rendering of a snapshot: surface density or a field, projected or cut");
  auto o = std::make_shared<Options>();
  cmd->add_option("snapshot", o->input, "snapshot (.h5/.hdf5), '-' = standard input")->required();
  cmd->add_option("-o,--output", o->output, "PNG file, '-' = standard output")->required();
  analyze::add_image_options(*cmd, o->image);
  cmd->callback([o] {
    const auto options = analyze::image_options(o->image);
    sph::io::ReadOptions read;
    read.required = sph::render::fields_needed(options);
    const auto snap = sph::io::read_snapshot(o->input, read);
    const auto map = sph::render::render_map(snap, options, o->input);
    const auto scale = sph::render::choose_scale(map.values, options);
    sph::render::compose_figure(map.values, map.view.pixels_x, map.view.pixels_y, scale, map.text)
        .write_png(o->output);
  });
});

}  // namespace
