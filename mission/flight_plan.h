#pragma once
#include <string>
#include <vector>

#include "mission/geo_frame.h"

namespace fleetmap::mission {

/// How every flight climbs and descends, planned and simulated alike.
inline constexpr double kClimbSpeedMps = 2.0;    ///< take-off
inline constexpr double kDescentSpeedMps = 1.0;  ///< landing
inline constexpr double kVerticalAccelMps2 = 1.0;

/// Time to fly `distance_m` from rest to rest, at most `vmax_mps`,
/// accelerating and braking at `amax_mps2` (a trapezoidal, or for a short
/// leg triangular, speed profile), s.
double TrapezoidTimeS(double distance_m, double vmax_mps, double amax_mps2);

/// What the vehicle does at a waypoint.
enum class WaypointAction { kTakeoff, kFly, kPhoto, kLand };

std::string ToString(WaypointAction action);

/// One waypoint of a flight plan.
struct Waypoint {
  LatLon position;
  Utm utm{0, 0};
  double altitude_m = 0.0;  ///< above the take-off point
  WaypointAction action = WaypointAction::kFly;
  double hold_s = 0.0;      ///< hover time before moving on
};

/// A waypoint at UTM `p` (its latitude and longitude from `frame`).
Waypoint MakeWaypoint(const GeoFrame& frame, const Utm& p, double altitude_m,
                      WaypointAction action, double hold_s);

/// A vehicle's whole flight: take-off, survey waypoints, landing. A
/// landing followed by a take-off (at the landing site) ends a sortie: the
/// landing's hold is the battery swap on the ground.
struct FlightPlan {
  std::string vehicle_id;
  double speed_mps = 5.0;
  double accel_mps2 = 2.0;     ///< from rest at each waypoint, to rest at the next
  double start_delay_s = 0.0;  ///< wait on the ground after the fleet's start
  /// Heading held for the whole flight (ENU, rad from east): the camera's
  /// image x axis lies across the flight lines, as the grid assumes.
  double yaw_rad = 0.0;
  std::vector<Waypoint> waypoints;

  /// 3-D length of the polyline through all waypoints, m.
  double LengthM() const;
  /// Number of kPhoto waypoints.
  int PhotoCount() const;
};

}  // namespace fleetmap::mission
