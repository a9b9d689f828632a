#include <cmath>
#include <sstream>

#include "planning/grid_options.h"
#include "planning/negotiation_options.h"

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

bool NegotiationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (double w : {alpha, beta, gamma, phi}) {
    if (!(w >= 0) || !std::isfinite(w)) {
      return fail("weights alpha, beta, gamma, phi must be finite and >= 0");
    }
  }
  if (!(alpha > 0)) return fail("alpha must be > 0");
  if (!(gamma < alpha)) {
    std::ostringstream m;
    m << "gamma (" << gamma << ") must be below alpha (" << alpha
      << "): an overlap that costs more than the area earns makes every counter-offer worth "
         "less than any offer, so the first claim would always win";
    return fail(m.str());
  }
  if (!(discount > 0 && discount < 1)) return fail("discount must be in (0, 1)");
  if (!(reserve_fraction >= 0 && reserve_fraction < 1)) {
    return fail("reserve_fraction must be in [0, 1)");
  }
  if (max_rounds < 1) return fail("max_rounds must be >= 1");
  if (max_restarts < 0) return fail("max_restarts must be >= 0");
  if (!(timeout_s > 0)) return fail("timeout_s must be > 0");
  return true;
}

}  // namespace fleetmap::planning
