#pragma once
// sphrun's diagnostics.tsv as columns by name (header row names them; every value a double),
// for tests that check conservation or the time step along a run; read by the library's
// numeric table parser, as `analyze conservation` reads it.
#include <map>
#include <string>
#include <vector>

#include "sph/io/numeric_table.hpp"

namespace sph::test {

inline std::map<std::string, std::vector<double>> read_diagnostics(const std::string& path) {
  const auto table = io::read_numeric_table(path, '\t');
  std::map<std::string, std::vector<double>> cols;
  for (const auto& name : table.header) cols[name] = table.values(name);
  return cols;
}

}  // namespace sph::test
