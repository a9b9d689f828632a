#include "planning/plan_export.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace fleetmap::planning {
namespace {

using nlohmann::json;

double Round(double v, double scale) { return std::round(v * scale) / scale; }

json RingJson(const mission::Ring& ring, const mission::GeoFrame& frame) {
  json coords = json::array();
  auto add = [&](const mission::Utm& p) {
    const mission::LatLon ll = frame.ToLatLon(p);
    coords.push_back({Round(ll.lon_deg, 1e7), Round(ll.lat_deg, 1e7)});
  };
  for (const mission::Utm& p : ring) add(p);
  if (!ring.empty()) add(ring.front());
  return coords;
}

}  // namespace

std::string PartitionGeoJson(const NegotiationResult& result,
                             const mission::GeoFrame& frame) {
  json features = json::array();
  for (const VehicleShare& s : result.shares) {
    json polygons = json::array();
    for (const mission::Polygon& p : s.area) {
      json rings = json::array({RingJson(p.outer, frame)});
      for (const mission::Ring& h : p.holes) rings.push_back(RingJson(h, frame));
      polygons.push_back(rings);
    }
    json props = {{"vehicle", s.id},
                  {"area_m2", Round(s.area_m2, 100)},
                  {"share", Round(s.share, 1e6)},
                  {"capacity_m2", Round(s.capacity_m2, 100)}};
    if (!s.note.empty()) props["note"] = s.note;
    features.push_back(
        {{"type", "Feature"},
         {"properties", props},
         {"geometry", polygons.empty()
                          ? json(nullptr)
                          : json{{"type", "MultiPolygon"}, {"coordinates", polygons}}}});
  }
  json doc = {{"type", "FeatureCollection"},
              {"name", "partition"},
              {"features", features}};
  return doc.dump(1) + "\n";
}

}  // namespace fleetmap::planning
