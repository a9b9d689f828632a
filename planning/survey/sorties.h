#pragma once
#include <functional>
#include <vector>

#include "mission/flight_plan.h"
#include "mission/geo_frame.h"

namespace fleetmap::planning {

/// What a vehicle's packs allow.
struct SortieLimits {
  double endurance_s = 0.0;   ///< one pack's flight time, the reserve kept
  int batteries = 1;          ///< packs it may use
  double swap_s = 120.0;      ///< on the ground between two sorties
};

/// How a flight was cut into sorties.
struct SortieSplit {
  int sorties = 1;
  std::vector<double> sortie_time_s;  ///< each, take-off to touchdown (estimate)
  double survey_time_s = 0.0;         ///< all sorties, without the swaps
  int photos_dropped = 0;             ///< photos beyond the last pack
  /// Flight time the dropped part still needed beyond the packs, s.
  double time_short_s = 0.0;
  /// Every photo is flown within the packs.
  bool fits() const { return photos_dropped == 0; }
};

/// Cuts a one-sortie flight (take-off, survey waypoints, landing) into
/// sorties whose every estimated flight time keeps the reserve: before a
/// waypoint whose leg and the way home from it would not fit in the pack,
/// the vehicle flies home (along `route`, at its altitude), lands, holds
/// for the swap, takes off again at the landing site and flies back (along
/// `route`) to that waypoint. When the packs run out, the rest is dropped
/// (SortieSplit::photos_dropped), so that the plan ends at home. Times
/// follow plan_timing (PlannedDurationS).
SortieSplit SplitIntoSorties(
    mission::FlightPlan* flight, const SortieLimits& limits, const mission::GeoFrame& frame,
    const std::function<std::vector<mission::Utm>(const mission::Utm&, const mission::Utm&)>& route);

/// The sorties of a flight: the waypoints from each take-off to its landing.
std::vector<mission::FlightPlan> SortiesOf(const mission::FlightPlan& flight);

}  // namespace fleetmap::planning
