#pragma once
// Numbers as text for messages and /Parameters records: one place for printf's %.*g.
#include <cstdio>
#include <string>

namespace sph {

/// `x` with `digits` significant digits (%.17g reads back exactly).
inline std::string format_number(double x, int digits = 10) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace sph
