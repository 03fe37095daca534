#include "sph/app/subcommands.hpp"

#include <map>
#include <vector>

namespace sph::app {
namespace {
std::map<std::string, std::vector<SubcommandSetup>>& registry() {
  static std::map<std::string, std::vector<SubcommandSetup>> r;  // constructed on first use
  return r;
}
}  // namespace

Subcommand::Subcommand(const std::string& program, SubcommandSetup setup) {
  registry()[program].push_back(std::move(setup));
}

void add_subcommands(const std::string& program, CLI::App& app) {
  for (auto& setup : registry()[program]) setup(app);
}

}  // namespace sph::app
