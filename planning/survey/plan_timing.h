#pragma once
#include <Eigen/Core>
#include <vector>

#include "mission/flight_plan.h"

namespace fleetmap::planning {

/// Planned flight time from waypoint `from` to waypoint `to` as the
/// simulated vehicle flies it: from rest to rest on the plan's speed and
/// acceleration; a landing flies there at altitude, then descends; a take-off
/// climbs at its site. Holds are not included, s.
double LegTimeS(const mission::FlightPlan& plan, const mission::Waypoint& from,
                const mission::Waypoint& to);

/// Beyond its hold, a photo waits for the vehicle to settle within
/// simulation.waypoint_radius_m: 0.18 s a photo on Belmonte and Mendoza
/// (backstepping, 5 m/s, 1 s holds), so 0.2 s.
inline constexpr double kPhotoSettleS = 0.2;

/// Time the vehicle spends at a waypoint before leaving it: its hold, and
/// at a photo the time to settle, s.
double StayS(const mission::Waypoint& w);

/// Planned arrival time at each waypoint after the fleet's start (start
/// delay included; a take-off's "arrival" is the top of its climb), s.
std::vector<double> WaypointTimesS(const mission::FlightPlan& plan);

/// Planned duration of a flight plan from its own take-off (holds and
/// battery swaps included), s.
double PlannedDurationS(const mission::FlightPlan& plan);

/// The least time any plan could take to fly the photos of `plan` by the
/// same flight-time model, s: the climb, the shortest transit from the
/// take-off site to a photo and from a photo to the landing site, every
/// photo's stay, one rest-to-rest leg of `spacing_m` (the grid's smallest
/// centre spacing) between each two photos, and the descent; and, when that
/// is more than one pack of `endurance_s` (0: no limit) holds, each sortie
/// the packs force: a descent, a climb and the shortest transit from a
/// photo to the landing site and back. 0 without photos.
double LowerBoundS(const mission::FlightPlan& plan, double spacing_m, double endurance_s = 0.0);

/// Position of a flight plan at time t after the fleet's start: UTM x, y
/// and altitude (0 on the ground: before take-off, during a swap, after
/// landing), for times that only grow, in constant time per call.
class PlannedTrack {
 public:
  explicit PlannedTrack(const mission::FlightPlan& plan);
  Eigen::Vector3d At(double t_s);

 private:
  const mission::FlightPlan& plan_;
  std::vector<double> times_;
  size_t leg_ = 1;  ///< the leg from waypoint leg_ - 1 to leg_
};

}  // namespace fleetmap::planning
