#pragma once
#include <string>
#include <vector>

#include "mission/geo_frame.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::planning {

/// QoS as flown: the target cells a photo was really taken over.
struct FlownCoverage {
  int target_cells = 0;        ///< as in the plan (eq. 14's denominator)
  int photographed_cells = 0;  ///< target cells with a photo taken over them
  double qos = 0.0;            ///< photographed / target
  std::vector<int> missed;     ///< target cells never photographed
};

/// A photo as taken: where the camera truly was and its ground footprint
/// (width across the flight lines, along the grid's u axis, as the
/// vehicle's yaw follows the grid).
struct TakenPhoto {
  mission::Utm position{0, 0};
  double footprint_w_m = 0.0;
  double footprint_h_m = 0.0;
};

/// The target cells (kTarget and kSecurity, as the plan's QoS counts them)
/// that lie wholly inside the footprint of at least one photo taken.
FlownCoverage MeasureFlownCoverage(const SurveyPlan& plan, const std::vector<TakenPhoto>& photos);

/// The missed cells as a GeoJSON FeatureCollection of polygons (lon, lat;
/// outer rings counter-clockwise), each with its `cell` name.
std::string MissedCellsGeoJson(const Grid& grid, const std::vector<int>& missed,
                               const mission::GeoFrame& frame);

}  // namespace fleetmap::planning
