#include "planning/survey/geofence.h"

#include <memory>
#include <ogr_geometry.h>

#include "mission/plane_geometry.h"

namespace fleetmap::planning {
namespace {

// Round joins of 4 segments a quarter circle: the grown hull's edges stay at
// least 0.92 x the margin from the hull.
constexpr int kQuarterSegments = 4;

// Counter-clockwise, as the report's GeoJSON of the fences needs them.
std::vector<mission::LatLon> ToLatLon(const mission::Ring& ring, const mission::GeoFrame& frame) {
  std::vector<mission::LatLon> out;
  out.reserve(ring.size());
  for (const mission::Utm& p : mission::Wound(ring, mission::kOuterWinding)) {
    out.push_back(frame.ToLatLon(p));
  }
  return out;
}

}  // namespace

Geofence FenceFor(const VehiclePlan& plan, const mission::Field& field,
                  const mission::GeoFrame& frame, double margin_m) {
  std::vector<mission::Utm> points = field.boundary;
  for (const mission::Waypoint& w : plan.flight.waypoints) points.push_back(w.utm);
  const mission::Ring hull = mission::ConvexHull(points);
  Geofence fence;
  const std::unique_ptr<OGRGeometry> shape = mission::ToOgr(mission::Polygon{hull, {}});
  const std::unique_ptr<OGRGeometry> grown(shape->Buffer(margin_m, kQuarterSegments));
  const std::vector<mission::Polygon> pieces =
      grown ? mission::PolygonsOf(*grown) : std::vector<mission::Polygon>{};
  fence.inclusion = ToLatLon(pieces.empty() ? hull : pieces.front().outer, frame);
  for (const mission::NoFlyZone& z : field.no_fly) fence.exclusions.push_back(ToLatLon(z.ring, frame));
  return fence;
}

}  // namespace fleetmap::planning
