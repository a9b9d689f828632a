#pragma once
#include <nlohmann/json.hpp>
#include <map>
#include <string>
#include <vector>

namespace fleetmap::reports {

/// One vehicle's time series for the charts (1 Hz).
struct VehicleSeries {
  std::string vehicle;
  std::vector<double> time_s, altitude_m, speed_mps, battery_pct, error_m, wind_mps;
  /// When each sortie after the first took off (s): the charts mark them.
  std::vector<double> sortie_starts_s;
};

/// A raster laid over the Leaflet map.
struct Overlay {
  std::string png_base64;            ///< empty when there is none
  double bounds[4] = {0, 0, 0, 0};   ///< south, west, north, east (degrees)
};

/// Everything the report shows; the pipeline gathers it from OUT/.
/// Sections without data (no planning for `mosaic --images`, no map before
/// the mosaic stage) are left out of the page.
struct ReportInputs {
  std::string title;          ///< "fleetmap report: belmonte", "fleetmap map: seneca"
  std::vector<std::string> stages;  ///< the stages in their order, for the timing table
  nlohmann::json summary;     ///< OUT/summary.json
  nlohmann::json timing;      ///< OUT/timing.json (an empty object when there is none)
  nlohmann::json partition;   ///< OUT/plan/partition.geojson
  nlohmann::json paths;       ///< OUT/plan/paths.geojson
  nlohmann::json footprints;  ///< GeoJSON polygons of the photos
  /// GeoJSON polygons of the .plan geofences: `vehicle` and `inclusion`
  /// (the no-fly zones, once, with inclusion false).
  nlohmann::json fences;
  nlohmann::json missed_cells;  ///< OUT/flight/missed_cells.geojson
  nlohmann::json checked_cells;  ///< `check`: the plan's cells with their `status`
  /// `check`: the flagged photos' previews (PNG, base64), by photo name.
  std::map<std::string, std::string> thumbnails_png_base64;
  std::vector<VehicleSeries> series;
  Overlay mosaic;             ///< the map, reduced
  Overlay vegetation;         ///< the vegetation index in colour (ColourIndex)
  nlohmann::json table_a1;    ///< [{controller, speed_mps, pe_pct}]; empty: no Table A.1
  std::string leaflet_js, leaflet_css, chart_js;  ///< inlined: the file works offline
};

/// OUT/report/index.html: one self-contained page with a Leaflet map (the
/// mosaic under the partition, paths, no-fly zones, and, to switch on, the
/// vegetation index, geofences, waypoints and photo footprints),
/// Chart.js charts per vehicle (altitude, speed, battery, tracking error,
/// wind), the seed's Tables II, VI, VII, VIII and A.1 beside fleetmap's
/// figures, QoS, the map's quality, the vegetation index's legend, every
/// photo not in the map and why, and timing.
std::string HtmlReport(const ReportInputs& in);

}  // namespace fleetmap::reports
