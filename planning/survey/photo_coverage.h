#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "planning/coverage/grid_options.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::planning {

/// A real photo as a check sees it: where its geotag puts it and the
/// ground it covers (corners in the plan's UTM metres, either winding).
struct PhotoView {
  mission::Utm position{0, 0};
  std::array<mission::Utm, 4> corners{mission::Utm::Zero(), mission::Utm::Zero(),
                                      mission::Utm::Zero(), mission::Utm::Zero()};
  bool usable = true;       ///< false: flagged (blurred, dark, ...)
};

enum class CellCover { kNotTarget, kCovered, kWeak, kMissed };

/// A cell held wholly by a footprint is weak when the footprint reaches
/// less than this fraction of the margin the plan's overlaps leave around
/// the cell beyond it (footprint grids; a fixed grid has no margin). The
/// geotags place the footprints, so the rest is left to their error.
inline constexpr double kWeakMarginFraction = 0.5;

/// The plan's target cells against the photos.
struct CellCheck {
  std::vector<CellCover> cover;        ///< per grid cell
  std::vector<int> covered, weak, missed;  ///< target cells, by index
  std::map<int, std::string> why_weak;
  int target_cells = 0;
};

/// Each target cell (kTarget and kSecurity, as the plan's QoS counts them):
/// covered when a usable photo holds it wholly with the margin, weak when
/// one holds it with less (its front or side overlap short of the asked)
/// or only flagged photos hold it, missed when none does.
CellCheck CheckCells(const SurveyPlan& plan, const GridOptions& options,
                     const std::vector<PhotoView>& views);

/// A planned capture point (a photo waypoint) and the photo nearest it.
struct CapturePoint {
  std::string vehicle;
  int seq = 0;                 ///< the waypoint's index in the vehicle's flight
  mission::Utm position{0, 0};
  double altitude_m = 0.0;
  int cell = -1;               ///< the grid cell it photographs
  int nearest_photo = -1;      ///< index into the views, -1 when none
  double distance_m = 0.0;
};

/// The plan's capture points, each with the nearest photo; a point with
/// none within `radius_m` has no photo near it.
std::vector<CapturePoint> MatchCapturePoints(const SurveyPlan& plan,
                                             const std::vector<PhotoView>& views);
/// How near a photo must be to a capture point to be its: half the cell's
/// short side.
double CaptureRadiusM(const Grid& grid);

}  // namespace fleetmap::planning
