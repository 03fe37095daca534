#include "sph/io/numeric_table.hpp"

#include <cstdlib>
#include <sstream>

#include "sph/core/error.hpp"
#include "sph/io/streams.hpp"

namespace sph::io {

namespace {
std::vector<std::string> split(const std::string& line, char delimiter) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, delimiter)) {
    if (!cell.empty() && cell.back() == '\r') cell.pop_back();
    out.push_back(cell);
  }
  return out;
}
}  // namespace

std::optional<std::size_t> NumericTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  return std::nullopt;
}

std::vector<double> NumericTable::values(const std::string& name) const {
  const auto k = column(name);
  if (!k) throw InputError(where, "lacks the column '" + name + "'");
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[*k]);
  return v;
}

NumericTable parse_numeric_table(const std::string& text, char delimiter,
                                 const std::string& where) {
  NumericTable t;
  t.where = where;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw InputError(where, "is empty (no header line)");
  t.header = split(line, delimiter);
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto cells = split(line, delimiter);
    if (cells.size() < t.header.size())
      throw InputError(where, "line " + std::to_string(lineno) + " has " +
                                  std::to_string(cells.size()) + " columns, the header " +
                                  std::to_string(t.header.size()));
    std::vector<double> row(t.header.size());
    for (std::size_t k = 0; k < t.header.size(); ++k) {
      char* end = nullptr;
      row[k] = std::strtod(cells[k].c_str(), &end);
      if (end == cells[k].c_str() || *end != '\0')
        throw InputError(where, "line " + std::to_string(lineno) + ", column " + t.header[k] +
                                    ": not a number ('" + cells[k] + "')");
    }
    t.rows.push_back(std::move(row));
  }
  if (t.rows.empty()) throw InputError(where, "has a header but no rows");
  return t;
}

NumericTable read_numeric_table(const std::string& path, char delimiter) {
  return parse_numeric_table(is_stream(path) ? read_standard_input() : read_file(path), delimiter,
                             path);
}

}  // namespace sph::io
