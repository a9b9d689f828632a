#pragma once
#include <vector>

#include "mission/field.h"
#include "mission/geo_frame.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::planning {

/// The geofence a vehicle's QGroundControl plan carries (WGS84, rings open).
struct Geofence {
  std::vector<mission::LatLon> inclusion;               ///< stay inside
  std::vector<std::vector<mission::LatLon>> exclusions;  ///< stay outside (no-fly zones)
};

/// The inclusion fence is the convex hull of the field boundary and every
/// waypoint of the vehicle's flight (sites and detours included), grown by
/// `margin_m` (GEOS buffer); the exclusions are the field's no-fly zones,
/// which every planned leg keeps clear of (see Detour).
Geofence FenceFor(const VehiclePlan& plan, const mission::Field& field,
                  const mission::GeoFrame& frame, double margin_m);

}  // namespace fleetmap::planning
