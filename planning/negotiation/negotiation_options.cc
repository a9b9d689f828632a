#include "planning/negotiation/negotiation_options.h"

#include <sstream>

namespace fleetmap::planning {

const OptionSchema<NegotiationOptions>& NegotiationOptions::Schema() {
  using O = NegotiationOptions;
  static const OptionSchema<O> schema = OptionSchema<O>()
        .Number("alpha", &O::alpha, Range::Positive(), "reward per m² of own area (eq. 2)")
        .Number("beta", &O::beta, Range::NonNegative(), "penalty per m² outside the field T0")
        .Number("gamma", &O::gamma, Range::NonNegative(),
                "penalty per m² shared with another agent's claim; below `alpha`")
        .Number("phi", &O::phi, Range::NonNegative(),
                "penalty per m between start position and area")
        .Number("discount", &O::discount, {0, 1, true, true},
                "Rubinstein discount factor per round")
        .Number("reserve_fraction", &O::reserve_fraction, Range::Fraction(),
                "endurance kept in reserve")
        .Integer("max_rounds", &O::max_rounds, {1, 100000}, "abort and restart past this")
        .Integer("max_restarts", &O::max_restarts, {0, 100}, "give up after this many restarts")
        .Number("timeout_s", &O::timeout_s, Range::Positive(),
                "how long an agent waits for a reply, s");
  return schema;
}

bool NegotiationOptions::IsValid(std::string* why) const {
  if (!Schema().Check(*this, why)) return false;
  if (!(gamma < alpha)) {
    std::ostringstream m;
    m << "gamma (" << gamma << ") must be below alpha (" << alpha
      << "): an overlap that costs more than the area earns makes every counter-offer worth "
         "less than any offer, so the first claim would always win";
    if (why) *why = m.str();
    return false;
  }
  return true;
}

}  // namespace fleetmap::planning
