#pragma once
#include <cstdio>
#include <string>

namespace fleetmap {

/// `v` with `digits` decimals, as messages and CSV files print numbers.
inline std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace fleetmap
