#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "mission/geo_frame.h"
#include "mission/geoid.h"
#include "planning/survey/geofence.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::planning {

/// A ring as GeoJSON coordinates: [lon, lat] at 7 decimals (~1 cm), closed
/// (the first position repeated at the end).
nlohmann::json GeoJsonRing(const mission::Ring& ring, const mission::GeoFrame& frame,
                           mission::Winding winding = mission::kOuterWinding);

/// A ring as KML coordinates ("lon,lat,0 ..."), closed, wound as asked.
std::string KmlCoordinates(const mission::Ring& ring, const mission::GeoFrame& frame,
                           mission::Winding winding);
/// The partition as RFC 7946 GeoJSON (WGS84, 7 decimals ~ 1 cm): one feature
/// per vehicle with `vehicle`, `area_m2`, `share` and, when it is out,
/// `note`.
std::string PartitionGeoJson(const NegotiationResult& result,
                             const mission::GeoFrame& frame);

/// What paths.geojson's third coordinate is above.
inline constexpr const char* kPathsHeightReference =
    "WGS84 ellipsoid (EPSG:4979): field elevation_m (EGM96) + altitude above take-off + "
    "EGM96 geoid height";

/// Each vehicle's flight as a GeoJSON LineString: (lon, lat, height above
/// the WGS84 ellipsoid, m), as RFC 7946 positions carry, which is
/// `ground_elevation_m` (above sea level) + the waypoint's altitude above
/// the take-off point + the EGM96 geoid height there. Properties:
/// `vehicle`, `height_reference`, `ground_elevation_m`,
/// `altitudes_above_takeoff_m` (one per position), `planner`, `altitude_m`,
/// `cells`, `turns`, `revisits`, `path_length_m`.
std::string PathsGeoJson(const SurveyPlan& plan, double ground_elevation_m,
                         const mission::Geoid& geoid);

/// waypoints.csv: vehicle,seq,lat,lon,alt_m,action,hold_s,time_s (planned
/// arrival after the fleet's start, take-off delays included).
std::string WaypointsCsv(const SurveyPlan& plan);

/// A QGroundControl .plan (JSON, file version 1, mission version 2):
/// take-off, a waypoint with a camera trigger (MAV_CMD_IMAGE_START_CAPTURE)
/// at each photo cell, plain waypoints for revisits and detours, land; the
/// home position is the take-off site. The geofence (version 2) holds
/// `fence`: one inclusion polygon and an exclusion polygon per no-fly zone;
/// the one rally point is the landing site at the survey altitude.
std::string QgcPlan(const VehiclePlan& plan, double cruise_speed_mps, const Geofence& fence);

/// KML for Google Earth / QGIS: the partition and every flight path.
std::string MissionKml(const NegotiationResult& negotiation,
                       const SurveyPlan& plan, const mission::GeoFrame& frame);

}  // namespace fleetmap::planning
