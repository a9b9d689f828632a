#include "imaging/check/photo_footprint.h"

#include <cmath>
#include <numbers>

#include "imaging/camera_model.h"

namespace fleetmap::imaging {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace

double CompassDeg(const Eigen::Vector2d& d) {
  return std::fmod(std::atan2(d.x(), d.y()) * kDegPerRad + 360.0, 360.0);
}

std::optional<GroundFootprint> FootprintOf(const Photo& photo, double heading_deg, double height_m) {
  // The gimbal's pitch (-90 straight down) as the aircraft's nose-up tilt
  // that points a fixed nadir camera the same way.
  const double tilt = photo.has_attitude ? photo.pitch_deg + 90.0 : 0.0;
  const double roll = photo.has_attitude ? photo.roll_deg : 0.0;
  const CameraPose pose = NadirCameraPose(
      Eigen::Vector3d::Zero(), RpyFromAircraftDeg(Eigen::Vector3d(heading_deg, tilt, roll)));
  const double fx = photo.focal_px, fy = photo.focal_px * photo.aspect;
  const double cx = photo.width_px / 2.0, cy = photo.height_px / 2.0;
  const double u[4] = {0.0, 1.0 * photo.width_px, 1.0 * photo.width_px, 0.0};
  const double v[4] = {0.0, 0.0, 1.0 * photo.height_px, 1.0 * photo.height_px};
  GroundFootprint f;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d d =
        pose.world_from_camera * Eigen::Vector3d((u[k] - cx) / fx, (v[k] - cy) / fy, 1.0);
    if (d.z() > -1e-6) return std::nullopt;  // the ray sees the sky
    const double t = height_m / -d.z();
    f.corners[k] = photo.gps.head<2>() + t * d.head<2>();
  }
  const Eigen::Vector3d axis = pose.world_from_camera.col(2);
  f.tilt_deg = std::acos(std::clamp(-axis.z(), -1.0, 1.0)) * kDegPerRad;
  f.height_m = height_m;
  f.gsd_m = height_m / -axis.z() / fx;
  f.heading_deg = std::fmod(std::fmod(heading_deg, 360.0) + 360.0, 360.0);
  return f;
}

std::vector<double> PhotoHeadingsDeg(const PhotoSet& set) {
  const std::vector<int> order = CaptureOrder(set);
  std::vector<double> heading(set.photos.size(), 0.0);
  for (size_t k = 0; k < order.size(); ++k) {
    const Photo& p = set.photos[order[k]];
    if (p.has_heading) {
      heading[order[k]] = p.heading_deg;
      continue;
    }
    if (order.size() < 2) continue;
    const Photo& a = set.photos[order[k + 1 < order.size() ? k : k - 1]];
    const Photo& b = set.photos[order[k + 1 < order.size() ? k + 1 : k]];
    heading[order[k]] = CompassDeg((b.gps - a.gps).head<2>());
  }
  return heading;
}

}  // namespace fleetmap::imaging
