#include "planning/survey/plan_export.h"

#include <cmath>
#include <numbers>
#include <iomanip>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/json_text.h"
#include "core/text_format.h"

namespace fleetmap::planning {
namespace {

using nlohmann::json;

double Round(double v, double scale) { return std::round(v * scale) / scale; }

}  // namespace

json GeoJsonRing(const mission::Ring& ring, const mission::GeoFrame& frame,
                 mission::Winding winding) {
  json coords = json::array();
  auto add = [&](const mission::Utm& p) {
    const mission::LatLon ll = frame.ToLatLon(p);
    coords.push_back({Round(ll.lon_deg, 1e7), Round(ll.lat_deg, 1e7)});
  };
  const mission::Ring wound = mission::Wound(ring, winding);
  for (const mission::Utm& p : wound) add(p);
  if (!wound.empty()) add(wound.front());
  return coords;
}

std::string KmlCoordinates(const mission::Ring& unwound, const mission::GeoFrame& frame,
                           mission::Winding winding) {
  const mission::Ring ring = mission::Wound(unwound, winding);
  std::ostringstream s;
  s << std::fixed << std::setprecision(7);
  for (size_t i = 0; i <= ring.size(); ++i) {
    const mission::LatLon ll = frame.ToLatLon(ring[i % ring.size()]);
    s << ll.lon_deg << "," << ll.lat_deg << ",0 ";
  }
  return s.str();
}

namespace {

json QgcItem(int id, int command, int frame, const json& params,
             const mission::Waypoint* w) {
  json item = {{"autoContinue", true}, {"command", command}, {"doJumpId", id},
               {"frame", frame},       {"params", params},   {"type", "SimpleItem"}};
  if (w) {
    item["AMSLAltAboveTerrain"] = nullptr;
    item["Altitude"] = Round(w->altitude_m, 100);
    item["AltitudeMode"] = 1;
  }
  return item;
}


json QgcFencePolygon(const std::vector<mission::LatLon>& ring, bool inclusion) {
  json points = json::array();
  for (const mission::LatLon& p : ring) points.push_back({Round(p.lat_deg, 1e7), Round(p.lon_deg, 1e7)});
  return {{"inclusion", inclusion}, {"polygon", points}, {"version", 1}};
}

}  // namespace

std::string PathsGeoJson(const SurveyPlan& plan, double ground_elevation_m,
                         const mission::Geoid& geoid) {
  json features = json::array();
  for (const VehiclePlan& v : plan.vehicles) {
    std::vector<mission::LatLon> at;
    for (const mission::Waypoint& w : v.flight.waypoints) at.push_back(w.position);
    const std::vector<double> undulation_m = geoid.UndulationsM(at);
    json coords = json::array(), relative = json::array();
    for (size_t i = 0; i < at.size(); ++i) {
      const mission::Waypoint& w = v.flight.waypoints[i];
      coords.push_back({Round(w.position.lon_deg, 1e7), Round(w.position.lat_deg, 1e7),
                        Round(ground_elevation_m + w.altitude_m + undulation_m[i], 100)});
      relative.push_back(Round(w.altitude_m, 100));
    }
    features.push_back(
        {{"type", "Feature"},
         {"properties",
          {{"vehicle", v.id},
           {"height_reference", kPathsHeightReference},
           {"ground_elevation_m", Round(ground_elevation_m, 100)},
           {"altitudes_above_takeoff_m", relative},
           {"planner", v.planner},
           {"altitude_m", Round(v.altitude_m, 100)},
           {"cells", v.cells},
           {"turns", v.turns},
           {"revisits", v.revisits},
           {"path_length_m", Round(v.path_length_m, 100)}}},
         {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}});
  }
  json doc = {{"type", "FeatureCollection"}, {"name", "paths"}, {"features", features}};
  return JsonText(doc, 1) + "\n";
}

std::string WaypointsCsv(const SurveyPlan& plan) {
  std::ostringstream s;
  s << "vehicle,seq,lat,lon,alt_m,action,hold_s,time_s\n";
  for (const VehiclePlan& v : plan.vehicles) {
    const std::vector<double> times = WaypointTimesS(v.flight);
    int seq = 0;
    for (const mission::Waypoint& w : v.flight.waypoints) {
      s << CsvField(v.id) << "," << seq << "," << std::fixed << std::setprecision(7)
        << w.position.lat_deg << "," << w.position.lon_deg << "," << std::setprecision(2)
        << w.altitude_m << "," << mission::ToString(w.action) << "," << w.hold_s << ","
        << std::setprecision(1) << times[seq] << "\n";
      ++seq;
    }
  }
  return s.str();
}

std::string QgcPlan(const VehiclePlan& plan, double cruise_speed_mps, const Geofence& fence) {
  // MAVLink: NAV_TAKEOFF 22, NAV_WAYPOINT 16, NAV_LAND 21,
  // IMAGE_START_CAPTURE 2000; frames: 3 = global, relative altitude,
  // 2 = mission (no position).
  json items = json::array();
  int id = 1;
  const auto& wps = plan.flight.waypoints;
  // MAVLink yaw: degrees clockwise from north, held for the survey.
  double heading = 90.0 - plan.flight.yaw_rad * 180.0 / std::numbers::pi;
  heading = Round(std::fmod(std::fmod(heading, 360.0) + 360.0, 360.0), 100);
  for (const mission::Waypoint& w : wps) {
    const double lat = Round(w.position.lat_deg, 1e7), lon = Round(w.position.lon_deg, 1e7);
    const double alt = Round(w.altitude_m, 100);
    switch (w.action) {
      case mission::WaypointAction::kTakeoff:
        items.push_back(QgcItem(id++, 22, 3, {0, 0, 0, nullptr, lat, lon, alt}, &w));
        break;
      case mission::WaypointAction::kFly:
        items.push_back(QgcItem(id++, 16, 3, {0, 0, 0, heading, lat, lon, alt}, &w));
        break;
      case mission::WaypointAction::kPhoto:
        items.push_back(QgcItem(id++, 16, 3, {Round(w.hold_s, 100), 0, 0, heading, lat, lon, alt}, &w));
        items.push_back(QgcItem(id++, 2000, 2, {0, 0, 1, 0, 0, 0, 0}, nullptr));
        break;
      case mission::WaypointAction::kLand:
        items.push_back(QgcItem(id++, 21, 3, {0, 0, 0, nullptr, lat, lon, 0}, &w));
        break;
    }
  }
  json home = json::array();
  json rally = json::array();
  if (!wps.empty()) {
    home = {Round(wps.front().position.lat_deg, 1e7), Round(wps.front().position.lon_deg, 1e7), 0};
    // The landing site, at the survey altitude: where a return goes.
    rally.push_back({Round(wps.back().position.lat_deg, 1e7),
                     Round(wps.back().position.lon_deg, 1e7), Round(plan.altitude_m, 100)});
  }
  json polygons = json::array();
  if (!fence.inclusion.empty()) polygons.push_back(QgcFencePolygon(fence.inclusion, true));
  for (const auto& z : fence.exclusions) polygons.push_back(QgcFencePolygon(z, false));
  json doc = {{"fileType", "Plan"},
              {"geoFence", {{"circles", json::array()}, {"polygons", polygons}, {"version", 2}}},
              {"groundStation", "QGroundControl"},
              {"mission",
               {{"cruiseSpeed", Round(cruise_speed_mps, 100)},
                {"firmwareType", 12},
                {"globalPlanAltitudeMode", 1},
                {"hoverSpeed", Round(cruise_speed_mps, 100)},
                {"items", items},
                {"plannedHomePosition", home},
                {"vehicleType", 2},
                {"version", 2}}},
              {"rallyPoints", {{"points", rally}, {"version", 2}}},
              {"version", 1}};
  return JsonText(doc, 4) + "\n";
}

std::string MissionKml(const NegotiationResult& negotiation, const SurveyPlan& plan,
                       const mission::GeoFrame& frame) {
  static const char* kColours[] = {"ff0000ff", "ff00aa00", "ffff0000", "ff00ffff",
                                   "ffff00ff", "ffffff00", "ff0080ff"};
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n"
    << "  <name>fleetmap mission</name>\n";
  for (size_t i = 0; i < 7; ++i) {
    s << "  <Style id=\"v" << i << "\"><LineStyle><color>" << kColours[i]
      << "</color><width>2</width></LineStyle><PolyStyle><color>40"
      << std::string(kColours[i]).substr(2) << "</color></PolyStyle></Style>\n";
  }
  s << "  <Folder><name>partition</name>\n";
  for (size_t i = 0; i < negotiation.shares.size(); ++i) {
    const VehicleShare& sh = negotiation.shares[i];
    for (const mission::Polygon& p : sh.area) {
      s << "    <Placemark><name>" << XmlEscape(sh.id) << "</name><styleUrl>#v" << i % 7
        << "</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>"
        << KmlCoordinates(p.outer, frame, mission::kOuterWinding)
        << "</coordinates></LinearRing></outerBoundaryIs>";
      for (const mission::Ring& h : p.holes) {
        s << "<innerBoundaryIs><LinearRing><coordinates>"
          << KmlCoordinates(h, frame, mission::kHoleWinding)
          << "</coordinates></LinearRing></innerBoundaryIs>";
      }
      s << "</Polygon></Placemark>\n";
    }
  }
  s << "  </Folder>\n  <Folder><name>paths</name>\n";
  for (size_t i = 0; i < plan.vehicles.size(); ++i) {
    const VehiclePlan& v = plan.vehicles[i];
    s << "    <Placemark><name>" << XmlEscape(v.id) << " path</name><styleUrl>#v" << i % 7
      << "</styleUrl><LineString><altitudeMode>relativeToGround</altitudeMode><coordinates>"
      << std::fixed << std::setprecision(7);
    for (const mission::Waypoint& w : v.flight.waypoints) {
      s << w.position.lon_deg << "," << w.position.lat_deg << "," << std::setprecision(2)
        << w.altitude_m << std::setprecision(7) << " ";
    }
    s << "</coordinates></LineString></Placemark>\n";
    s.unsetf(std::ios::fixed);
  }
  s << "  </Folder>\n</Document>\n</kml>\n";
  return s.str();
}

std::string PartitionGeoJson(const NegotiationResult& result,
                             const mission::GeoFrame& frame) {
  json features = json::array();
  for (const VehicleShare& s : result.shares) {
    json polygons = json::array();
    for (const mission::Polygon& p : s.area) {
      json rings = json::array({GeoJsonRing(p.outer, frame)});
      for (const mission::Ring& h : p.holes) {
        rings.push_back(GeoJsonRing(h, frame, mission::kHoleWinding));
      }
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
  return JsonText(doc, 1) + "\n";
}

}  // namespace fleetmap::planning
