#include "mission/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/text_format.h"

namespace fleetmap::mission {
namespace {

// A value for a message, however large or small: 4.5, 1e-300.
std::string Printed(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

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
  if (!(focal_length_mm >= kMinFocalLengthMm && focal_length_mm <= kMaxFocalLengthMm)) {
    return "focal length " + Printed(focal_length_mm) + " mm: a survey camera's is " +
           Printed(kMinFocalLengthMm) + " to " + Printed(kMaxFocalLengthMm) + " mm";
  }
  for (double side : {sensor_width_mm, sensor_height_mm}) {
    if (!(side >= kMinSensorMm && side <= kMaxSensorMm)) {
      return "sensor side " + Printed(side) + " mm: a camera's sensor is " +
             Printed(kMinSensorMm) + " to " + Printed(kMaxSensorMm) + " mm a side";
    }
  }
  const double widest = std::max(HfovDeg(), VfovDeg());
  if (widest > kMaxFovDeg) {
    return "its field of view is " + Fixed(widest, 1) + " degrees, wider than the " +
           Fixed(kMaxFovDeg, 0) + " degrees that a pinhole camera holds (a fisheye); give the " +
           "focal length and sensor size, or hfov_deg, of a mapping camera";
  }
  return "";
}

}  // namespace fleetmap::mission
