#pragma once
#include <Eigen/Core>

namespace fleetmap::control_sim {

/// The Frenet-Serret description of a path at one point (seed §4, eq. 13):
/// the moving frame (tangent T, normal N, binormal B), the speed along the
/// path and its rate, the curvature and the torsion, and the jerk resolved
/// in the frame. From the path's velocity v, acceleration a and jerk j:
/// T = v / |v|, B = v x a / |v x a|, N = B x T, curvature = |v x a| / |v|^3,
/// torsion = (v x a) . j / |v x a|^2, so that a = speed' T + curvature
/// speed^2 N and j . B = curvature torsion speed^3.
struct FrenetSerret {
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
  Eigen::Vector3d binormal = Eigen::Vector3d::UnitZ();
  double speed_mps = 0.0;
  double speed_rate_mps2 = 0.0;   ///< d|v|/dt, a . T
  double curvature_per_m = 0.0;   ///< 0 on a straight path (N, B then any)
  double torsion_per_m = 0.0;     ///< 0 on a plane path
  Eigen::Vector3d jerk_tnb = Eigen::Vector3d::Zero();  ///< j in (T, N, B), m/s^3

  /// The acceleration and the jerk rebuilt from the frame, ENU.
  Eigen::Vector3d Acceleration() const;
  Eigen::Vector3d Jerk() const;
  /// The frame's angular velocity (Darboux vector), speed (torsion T +
  /// curvature B), rad/s, ENU.
  Eigen::Vector3d Darboux() const;
};

FrenetSerret FrenetSerretOf(const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                            const Eigen::Vector3d& jerk);

/// The attitude set-point the path itself demands of a multirotor, and its
/// rate: the thrust m (a + g) along the body z axis at heading `yaw`, from
/// the frame's acceleration; the body rates from the frame's jerk (the
/// thrust direction turns at (I - z z^T) j / |a + g|: the in-plane part of
/// the jerk through the normal, the out-of-plane part through the torsion)
/// and the yaw rate.
struct AttitudeSetPoint {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< body -> ENU
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();           ///< roll, pitch, yaw, rad
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();    ///< rad/s
};
/// The body frame (columns x, y, z; body -> ENU) whose z axis is the unit
/// vector `z_body` and whose x axis points at heading `yaw`.
Eigen::Matrix3d BodyFrameFor(const Eigen::Vector3d& z_body, double yaw);

AttitudeSetPoint SetPointOf(const FrenetSerret& path, double yaw, double yaw_rate);

}  // namespace fleetmap::control_sim
