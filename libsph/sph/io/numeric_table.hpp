#pragma once
// Numeric tables as the programs write them (CSV profiles, TSV diagnostics): a header line of
// column names, then rows of numbers ("nan" and "inf" allowed). InputError names the file, the
// line and the column of anything else.
#include <optional>
#include <string>
#include <vector>

namespace sph::io {

struct NumericTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::optional<std::size_t> column(const std::string& name) const;
  /// The column's values; InputError(where) if the table lacks it.
  std::vector<double> values(const std::string& name) const;
  std::string where;
};

/// Parse `text` split by `delimiter` (',' or '\t'); `where` names it in messages. Rows shorter
/// than the header are errors; an empty table (no rows) is an error.
NumericTable parse_numeric_table(const std::string& text, char delimiter, const std::string& where);

/// Read a file ('-': standard input) and parse it.
NumericTable read_numeric_table(const std::string& path, char delimiter);

}  // namespace sph::io
