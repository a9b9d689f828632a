#pragma once
#include <string>

#include "mission/camera.h"
#include "mission/field.h"
#include "mission/platform.h"

namespace fleetmap::mission {

/// The highest survey altitude fleetmap plans for, m above the take-off
/// point (the `altitude_m` key's maximum).
inline constexpr double kMaxAltitudeM = 500.0;
/// The fastest a survey vehicle flies, m/s (144 km/h: above any mapping
/// multirotor's or fixed wing's cruise); the speed keys' maximum.
inline constexpr double kMaxSurveySpeedMps = 40.0;

/// One member of the fleet, as configured.
struct Vehicle {
  std::string id;
  Platform platform;
  Camera camera;
  double altitude_m = 30.0;  ///< survey altitude above the take-off point
  double speed_mps = 5.0;    ///< reference speed between waypoints
  Site takeoff;              ///< where it starts (its position, seed §2)
  Site landing;              ///< where it must end
  int batteries = 1;         ///< packs it may fly its share on (sorties)

  /// Flight time available for the survey after the reserve, s.
  double EnduranceS(double reserve_fraction) const {
    return platform.autonomy_min * 60.0 * (1.0 - reserve_fraction);
  }
  /// Ground footprint of one photo at the survey altitude.
  Footprint FootprintM() const { return camera.FootprintAt(altitude_m); }
};

}  // namespace fleetmap::mission
