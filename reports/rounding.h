#pragma once
#include <cmath>

namespace fleetmap::reports {

/// `v` rounded to `decimals` places, for stable, readable JSON and CSV.
inline double Round(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

}  // namespace fleetmap::reports
