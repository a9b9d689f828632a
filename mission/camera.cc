#include "mission/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fleetmap::mission {

double Camera::HfovDeg() const {
  return 2.0 * std::atan(sensor_width_mm / (2.0 * focal_length_mm)) * 180.0 /
         std::numbers::pi;
}

double Camera::VfovDeg() const {
  return 2.0 * std::atan(sensor_height_mm / (2.0 * focal_length_mm)) * 180.0 /
         std::numbers::pi;
}

Footprint Camera::FootprintAt(double altitude_m) const {
  return {altitude_m * sensor_width_mm / focal_length_mm,
          altitude_m * sensor_height_mm / focal_length_mm};
}

double Camera::GsdAt(double altitude_m) const {
  const Footprint f = FootprintAt(altitude_m);
  return std::max(f.width_m / width_px, f.height_m / height_px);
}

std::string Camera::Problem() const {
  if (width_px < 16 || height_px < 16) return "resolution below 16 x 16 px";
  if (width_px > 20000 || height_px > 20000) return "resolution above 20000 px";
  if (!(focal_length_mm > 0) || !std::isfinite(focal_length_mm)) {
    return "focal length must be a positive number of mm";
  }
  if (!(sensor_width_mm > 0) || !(sensor_height_mm > 0) ||
      !std::isfinite(sensor_width_mm) || !std::isfinite(sensor_height_mm)) {
    return "sensor size must be positive mm";
  }
  return "";
}

}  // namespace fleetmap::mission
