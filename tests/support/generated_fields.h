#pragma once
#include <string>
#include <vector>

#include "mission/mission.h"

/// Generated missions for tests and benchmarks: fixed seeds, UTM zone 30N.
namespace fleetmap::testing_support {

inline const mission::Utm kCentre(500000.0, 4450000.0);

/// A rectangle w x h m centred on `c`.
mission::Ring Rect(double w, double h, const mission::Utm& c = kCentre);

/// A vehicle of a built-in platform at 30 m and 5 m/s, taking off and
/// landing at `start`.
mission::Vehicle MakeVehicle(const std::string& id, const std::string& platform,
                             const mission::Utm& start,
                             const mission::GeoFrame& frame);

/// A mission over `boundary` with `holes` as no-fly zones and no vehicles.
mission::Mission MakeMission(mission::Ring boundary,
                             std::vector<mission::Ring> holes = {});

/// A random field, convex (kind 0), star-shaped non-convex (1) or with a
/// hole (2), by seed % 3; and 2 + seed % 6 vehicles around it, unless
/// `agents` > 0. Radius 120-240 m.
mission::Mission RandomMission(int seed, int* kind_out, int agents = 0);

}  // namespace fleetmap::testing_support
