// analyze image SNAP --field Densities -o snap.png [--projection xy|xz|yz] [--slice]:
// quick-look PNG through VTK's imaging classes, headless (sph/analysis/quicklook_image.hpp).
#include <memory>
#include <string>

#include "sph/analysis/quicklook_image.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/snapshot.hpp"

namespace {

struct Options {
  std::string input, output;
  sph::analysis::ImageOptions image;
};

sph::app::Subcommand image_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "image", "quick-look PNG of a field: mass-weighted projection or central slice");
  auto o = std::make_shared<Options>();
  cmd->add_option("snapshot", o->input, "snapshot (.h5/.hdf5), '-' = standard input")->required();
  cmd->add_option("--field", o->image.field, "SWIFT dataset name, e.g. Densities, Pressures")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "PNG file")->required();
  cmd->add_option("--projection", o->image.projection, "image plane")
      ->check(CLI::IsMember({"xy", "xz", "yz"}))
      ->capture_default_str();
  cmd->add_flag("--slice", o->image.slice, "particles within h of the centre plane only");
  cmd->add_option("--width", o->image.width, "pixels")
      ->check(sph::app::at_least(1))
      ->capture_default_str();
  cmd->callback([o] {
    sph::io::ReadOptions read;
    read.required = {sph::Field::position, sph::Field::mass};
    const auto snap = sph::io::read_snapshot(o->input, read);
    sph::analysis::write_quicklook_png(snap.particles, o->image, o->output, o->input);
  });
});

}  // namespace
