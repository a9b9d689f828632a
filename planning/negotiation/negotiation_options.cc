#include "planning/negotiation/negotiation_options.h"

#include <cmath>
#include <sstream>

namespace fleetmap::planning {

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
