#pragma once
#include <string>
#include <vector>

namespace fleetmap::imaging {

/// What one photo says about its height: its geotag's altitude, the
/// drone's own height above take-off (DJI XMP), and the heights above the
/// ground that its pairs' image scale against the GPS baselines give.
struct HeightClues {
  bool has_altitude = false;
  double altitude_m = 0.0;
  bool has_relative_altitude = false;
  double relative_altitude_m = 0.0;
  std::vector<double> scale_heights_m;  ///< baseline / image shift x focal, per pair
};

/// The photos' heights above a common ground. A survey is flown at one
/// height; consumer GPS altitudes drift slowly by tens of metres, and the
/// photos of the climb after take-off and of the descent are far below.
struct FlightHeights {
  bool known = false;            ///< some pair gave an image scale
  double ground_z_m = 0.0;       ///< in the geotags' altitude datum
  double survey_height_m = 0.0;  ///< median of the pairs' image-scale heights
  /// The altitudes' drift at each photo: their running median (15 photos,
  /// in capture order, survey photos only) less its median over the flight.
  std::vector<double> drift_m;
  double altitude_drift_m = 0.0;  ///< the drift's range over the flight
  std::vector<double> height_m;   ///< each photo's starting height above the ground
  /// Why a photo is left out ("" when it is kept).
  std::vector<std::string> left_out;
};

/// Photos more than this factor below or above the survey's height (by
/// their altitude against the running median of their neighbours', or by
/// their relative altitude) are not survey photos.
constexpr double kSurveyHeightFactor = 1.6;

/// `order` lists the photos in capture order.
FlightHeights EstimateHeights(const std::vector<HeightClues>& photos, const std::vector<int>& order);

}  // namespace fleetmap::imaging
