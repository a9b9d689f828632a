#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "mission/camera.h"

namespace fleetmap::imaging {

/// Where a camera is and where it looks: position in metres (east, north,
/// up) and the rotation from the camera frame (OpenCV: x right, y down, z
/// along the optical axis) to the world frame (ENU).
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d world_from_camera = Eigen::Matrix3d::Identity();
};

/// The pose of a nadir camera fixed under a vehicle with the given roll,
/// pitch and yaw (ZYX, rad; ENU world, FLU body): the optical axis is the
/// body's down axis and the top of the image points forward.
CameraPose NadirCameraPose(const Eigen::Vector3d& position, const Eigen::Vector3d& rpy);

/// Roll, pitch, yaw (ZYX, rad) of the ENU/FLU convention as the angles
/// drones and photogrammetry tools write: heading clockwise from north,
/// pitch positive nose up, roll positive right wing down, degrees.
Eigen::Vector3d AircraftAnglesDeg(const Eigen::Vector3d& rpy);
/// The inverse: (heading, pitch, roll) degrees to ENU/FLU roll, pitch, yaw.
Eigen::Vector3d RpyFromAircraftDeg(const Eigen::Vector3d& heading_pitch_roll_deg);

/// Pinhole camera with radial distortion x_d = x_u (1 + k1 r^2 + k2 r^4) in
/// normalised coordinates, principal point at the image centre.
class CameraModel {
 public:
  CameraModel(const mission::Camera& camera, double k1, double k2);

  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  double k1() const { return k1_; }
  double k2() const { return k2_; }

  /// Pixel (distorted image) of a point in the camera frame; false behind
  /// the camera.
  bool Project(const Eigen::Vector3d& p_camera, cv::Point2d* pixel) const;
  /// Undistorted normalised ray (x, y, 1) through the centre of each pixel
  /// (CV_32FC2: x, y), computed once.
  const cv::Mat& Rays() const { return rays_; }
  /// Ground points (metres east and north of `origin`, CV_32FC2) that every
  /// pixel sees on the plane z = 0; pixels that see no ground get NaN.
  void GroundPoints(const CameraPose& pose, const Eigen::Vector2d& origin, cv::Mat* world) const;

 private:
  int width_, height_;
  double fx_, fy_, cx_, cy_, k1_, k2_;
  cv::Mat rays_;
};

}  // namespace fleetmap::imaging
