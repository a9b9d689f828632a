#pragma once
#include <cmath>
#include <nlohmann/json.hpp>

namespace fleetmap::reports {

/// `v` rounded to `decimals` places, for stable, readable JSON and CSV.
inline double Round(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

/// Round(v, decimals), or null for a figure there is none of (infinite:
/// the closest approach of a fleet of one).
inline nlohmann::json RoundOrNull(double v, int decimals) {
  return std::isfinite(v) ? nlohmann::json(Round(v, decimals)) : nlohmann::json();
}

}  // namespace fleetmap::reports
