#pragma once
#include <string>
#include <vector>

#include "mission/geo_frame.h"

namespace fleetmap::mission {

/// What the vehicle does at a waypoint.
enum class WaypointAction { kTakeoff, kFly, kPhoto, kLand };

std::string ToString(WaypointAction action);
/// Parses "takeoff", "fly", "photo", "land"; throws fleetmap::Error otherwise.
WaypointAction WaypointActionFromString(const std::string& text);

/// One waypoint of a flight plan.
struct Waypoint {
  LatLon position;
  Utm utm{0, 0};
  double altitude_m = 0.0;  ///< above the take-off point
  WaypointAction action = WaypointAction::kFly;
  double hold_s = 0.0;      ///< hover time before moving on
};

/// A vehicle's whole flight: take-off, survey waypoints, landing.
struct FlightPlan {
  std::string vehicle_id;
  double speed_mps = 5.0;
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
