#pragma once
#include <string>

namespace fleetmap::mission {

/// What a survey camera can be: beyond these a camera in a mission file is
/// a mistake, not a camera (a pinhole model of a lens wider than
/// kMaxFovDeg is a fisheye's, whose ground size runs to infinity at 180).
inline constexpr double kMinFocalLengthMm = 0.5;
inline constexpr double kMaxFocalLengthMm = 1000.0;
inline constexpr double kMinSensorMm = 0.5;
inline constexpr double kMaxSensorMm = 100.0;
inline constexpr double kMaxFovDeg = 150.0;
/// The ground sampling distances surveys fly, m per pixel: from close-up
/// plant phenotyping to a coarse overview.
inline constexpr double kMinSurveyGsdM = 0.0005;
inline constexpr double kMaxSurveyGsdM = 1.0;

/// Ground size of one photo, m.
struct Footprint {
  double width_m = 0.0;   ///< across the image x axis
  double height_m = 0.0;  ///< across the image y axis
};

/// A pinhole camera looking straight down. Ground size follows seed §5.3.2:
/// tau_d / tau_h = I_d / l (ground dimension / altitude = sensor dimension /
/// focal length).
struct Camera {
  std::string name = "default";
  std::string make = "fleetmap";
  std::string model = "synthetic";
  int width_px = 1280;
  int height_px = 960;
  double focal_length_mm = 4.5;
  double sensor_width_mm = 6.17;  ///< 1/2.3" sensor
  double sensor_height_mm = 4.55;

  /// Horizontal (x) field of view, degrees.
  double HfovDeg() const;
  /// Vertical (y) field of view, degrees.
  double VfovDeg() const;
  /// Ground footprint at `altitude_m` above ground.
  Footprint FootprintAt(double altitude_m) const;
  /// Ground sampling distance at `altitude_m`, m per pixel (the coarser axis).
  double GsdAt(double altitude_m) const;
  /// Focal length in pixels (x axis).
  double FocalPx() const { return focal_length_mm / sensor_width_mm * width_px; }
  /// Why the camera is unusable ("" when it is fine).
  std::string Problem() const;
};

}  // namespace fleetmap::mission
