#include "mission/flight_plan.h"

#include <Eigen/Core>
#include <cmath>

namespace fleetmap::mission {

std::string ToString(WaypointAction action) {
  switch (action) {
    case WaypointAction::kTakeoff: return "takeoff";
    case WaypointAction::kFly: return "fly";
    case WaypointAction::kPhoto: return "photo";
    case WaypointAction::kLand: return "land";
  }
  return "fly";
}

double TrapezoidTimeS(double d, double vmax, double amax) {
  if (d < 1e-9) return 0.0;
  const double ta = vmax / amax;
  if (amax * ta * ta >= d) return 2.0 * std::sqrt(d / amax);
  return 2 * ta + (d - amax * ta * ta) / vmax;
}

Waypoint MakeWaypoint(const GeoFrame& frame, const Utm& p, double altitude_m,
                      WaypointAction action, double hold_s) {
  Waypoint w;
  w.utm = p;
  w.position = frame.ToLatLon(p);
  w.altitude_m = altitude_m;
  w.action = action;
  w.hold_s = hold_s;
  return w;
}

double FlightPlan::LengthM() const {
  double len = 0.0;
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const Waypoint &a = waypoints[i - 1], &b = waypoints[i];
    Eigen::Vector3d d(b.utm.x() - a.utm.x(), b.utm.y() - a.utm.y(),
                      b.altitude_m - a.altitude_m);
    len += d.norm();
  }
  return len;
}

int FlightPlan::PhotoCount() const {
  int n = 0;
  for (const Waypoint& w : waypoints) n += w.action == WaypointAction::kPhoto;
  return n;
}

}  // namespace fleetmap::mission
