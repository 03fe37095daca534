#pragma once
// Subcommands register themselves, one file each (`analyze/cmd_clumps.cpp`, ...), so that a
// program's main() does not change when a subcommand is added:
//
//   static sph::app::Subcommand clumps("analyze", [](CLI::App& parent) {
//     auto* cmd = parent.add_subcommand("clumps", "friends-of-friends clumps");
//     ... options ...
//     cmd->callback([=] { ... });   // the work; throw sph::InputError on bad input
//   });
//
// main() calls `sph::app::add_subcommands("analyze", app)`.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace sph::app {

using SubcommandSetup = std::function<void(CLI::App& parent)>;

/// Registers `setup` for `program` at static-initialisation time.
struct Subcommand {
  Subcommand(const std::string& program, SubcommandSetup setup);
};

/// Call every setup registered for `program`, in name order of registration files.
void add_subcommands(const std::string& program, CLI::App& app);

}  // namespace sph::app
