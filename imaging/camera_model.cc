#include "imaging/camera_model.h"

#include <cmath>
#include <numbers>
#include <limits>

namespace fleetmap::imaging {

CameraPose NadirCameraPose(const Eigen::Vector3d& position, const Eigen::Vector3d& rpy) {
  const Eigen::Matrix3d world_from_body =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  // Camera x = body right (-y), camera y = body back (-x), camera z = body
  // down (-z).
  Eigen::Matrix3d body_from_camera;
  body_from_camera << 0, -1, 0,  //
      -1, 0, 0,                  //
      0, 0, -1;
  CameraPose pose;
  pose.position = position;
  pose.world_from_camera = world_from_body * body_from_camera;
  return pose;
}

Eigen::Vector3d AircraftAnglesDeg(const Eigen::Vector3d& rpy) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  double heading = 90.0 - rpy.z() * kDeg;
  heading = std::fmod(std::fmod(heading, 360.0) + 360.0, 360.0);
  return {heading, -rpy.y() * kDeg, rpy.x() * kDeg};
}

Eigen::Vector3d RpyFromAircraftDeg(const Eigen::Vector3d& hpr) {
  constexpr double kRad = std::numbers::pi / 180.0;
  return {hpr.z() * kRad, -hpr.y() * kRad, (90.0 - hpr.x()) * kRad};
}

CameraModel::CameraModel(const mission::Camera& camera, double k1, double k2)
    : width_(camera.width_px),
      height_(camera.height_px),
      fx_(camera.focal_length_mm / camera.sensor_width_mm * camera.width_px),
      fy_(camera.focal_length_mm / camera.sensor_height_mm * camera.height_px),
      cx_(camera.width_px / 2.0),
      cy_(camera.height_px / 2.0),
      k1_(k1),
      k2_(k2) {
  rays_.create(height_, width_, CV_32FC2);
  for (int v = 0; v < height_; ++v) {
    cv::Vec2f* row = rays_.ptr<cv::Vec2f>(v);
    for (int u = 0; u < width_; ++u) {
      const double xd = (u + 0.5 - cx_) / fx_, yd = (v + 0.5 - cy_) / fy_;
      // Invert the radial model by fixed-point iteration.
      double x = xd, y = yd;
      for (int it = 0; it < 20; ++it) {
        const double r2 = x * x + y * y;
        const double f = 1 + k1_ * r2 + k2_ * r2 * r2;
        x = xd / f;
        y = yd / f;
      }
      row[u] = cv::Vec2f(static_cast<float>(x), static_cast<float>(y));
    }
  }
}

bool CameraModel::Project(const Eigen::Vector3d& p, cv::Point2d* pixel) const {
  if (p.z() <= 1e-9) return false;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double f = 1 + k1_ * r2 + k2_ * r2 * r2;
  *pixel = cv::Point2d(cx_ + fx_ * x * f, cy_ + fy_ * y * f);
  return true;
}

void CameraModel::GroundPoints(const CameraPose& pose, const Eigen::Vector2d& origin,
                               cv::Mat* world) const {
  world->create(height_, width_, CV_32FC2);
  const Eigen::Matrix3d& R = pose.world_from_camera;
  const Eigen::Vector3d c = pose.position;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < height_; ++v) {
    const cv::Vec2f* ray = rays_.ptr<cv::Vec2f>(v);
    cv::Vec2f* out = world->ptr<cv::Vec2f>(v);
    for (int u = 0; u < width_; ++u) {
      const Eigen::Vector3d d = R * Eigen::Vector3d(ray[u][0], ray[u][1], 1.0);
      if (d.z() >= -1e-6) {
        out[u] = cv::Vec2f(nan, nan);
        continue;
      }
      const double t = -c.z() / d.z();
      out[u] = cv::Vec2f(static_cast<float>(c.x() + t * d.x() - origin.x()),
                         static_cast<float>(c.y() + t * d.y() - origin.y()));
    }
  }
}

}  // namespace fleetmap::imaging
