#include "sph/analysis/run_files.hpp"

#include <algorithm>
#include <filesystem>
#include <regex>
#include <utility>

#include "sph/core/error.hpp"

namespace sph::analysis {

namespace fs = std::filesystem;

std::vector<std::string> snapshot_paths(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  static const std::regex pattern(R"(snapshot_(\d+)\.(h5|hdf5))");
  for (const auto& input : inputs) {
    std::error_code ec;
    if (input == "-") {
      out.push_back(input);
      continue;
    }
    if (!fs::exists(input, ec)) throw InputError(input, "no such file or folder");
    if (!fs::is_directory(input, ec)) {
      out.push_back(input);
      continue;
    }
    std::vector<std::pair<long long, std::string>> found;
    for (const auto& entry : fs::directory_iterator(input, ec)) {
      std::smatch m;
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && std::regex_match(name, m, pattern))
        found.emplace_back(std::stoll(m[1].str()), entry.path().string());
    }
    if (ec) throw InputError(input, "cannot list the folder (" + ec.message() + ")");
    if (found.empty())
      throw InputError(input, "run folder holds no snapshots (expected snapshot_NNNN.h5)");
    std::sort(found.begin(), found.end());
    for (auto& f : found) out.push_back(std::move(f.second));
  }
  return out;
}

}  // namespace sph::analysis
