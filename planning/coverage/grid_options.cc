#include "planning/coverage/grid_options.h"

#include <cmath>

namespace fleetmap::planning {

std::string ToString(GridMode mode) {
  return mode == GridMode::kFixed ? "fixed" : "footprint";
}

std::string ToString(Separation separation) {
  return separation == Separation::kAltitude ? "altitude" : "strips";
}

bool GridOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (mode == GridMode::kFixed && (rows < 1 || cols < 1)) {
    return fail("rows and cols must be >= 1");
  }
  if (!(front_overlap >= 0 && front_overlap < 1)) {
    return fail("front_overlap must be in [0, 1)");
  }
  if (!(side_overlap >= 0 && side_overlap < 1)) {
    return fail("side_overlap must be in [0, 1)");
  }
  if (!std::isfinite(angle_deg)) return fail("angle_deg must be finite");
  if (!(min_separation_m >= 0)) return fail("min_separation_m must be >= 0");
  if (!(no_fly_margin_m >= 0)) return fail("no_fly_margin_m must be >= 0");
  if (!(fence_margin_m > 0)) return fail("fence_margin_m must be > 0");
  if (max_cells < 1) return fail("max_cells must be >= 1");
  return true;
}

}  // namespace fleetmap::planning
