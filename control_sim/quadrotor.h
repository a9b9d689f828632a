#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mission/platform.h"

namespace fleetmap::control_sim {

/// Rigid-body state in the local ENU frame (x east, y north, z up; metres
/// from the mission origin) and the FLU body frame.
struct QuadState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body -> world
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();    ///< body angular rates, rad/s
  Eigen::Vector4d rotor_speed = Eigen::Vector4d::Zero();  ///< rad/s
};

/// A "+" quadrotor: rotor 1 on +x, 2 on +y, 3 on -x, 4 on -y; 1 and 3 spin
/// clockwise seen from above. Thrust k_f w^2 along body z, yaw torque
/// moment_coeff x thrust, first-order motors (faster up than down), linear
/// drag on the velocity relative to the air, gravity. Integrated with RK4.
class Quadrotor {
 public:
  explicit Quadrotor(const mission::PlatformPhysics& physics);

  const mission::PlatformPhysics& physics() const { return p_; }
  /// Rotor speeds giving total thrust `thrust_n` and body torques `torque`
  /// (N m), clamped to [0, max_rotor_speed].
  Eigen::Vector4d Mix(double thrust_n, const Eigen::Vector3d& torque) const;
  /// Thrust (N) and body torques (N m) of the given rotor speeds.
  void Forces(const Eigen::Vector4d& w, double* thrust_n, Eigen::Vector3d* torque) const;
  /// Advances `state` by dt with rotor speed commands and the air velocity.
  void Step(QuadState* state, const Eigen::Vector4d& command,
            const Eigen::Vector3d& wind, double dt) const;
  /// Angular acceleration the rotors can give on each body axis around
  /// hover (half their differential range), rad/s^2.
  Eigen::Vector3d MaxAngularAcceleration() const;
  /// Rotor speed at which the vehicle hovers.
  double HoverRotorSpeed() const;
  /// Acceleration of the state (what an accelerometer measures, less
  /// gravity), world frame.
  Eigen::Vector3d Acceleration(const QuadState& s, const Eigen::Vector3d& wind) const;

 private:
  struct Derivative {
    Eigen::Vector3d dp, dv;
    Eigen::Vector4d dq;  // quaternion derivative (w, x, y, z)
    Eigen::Vector3d dw;
    Eigen::Vector4d drotor;
  };
  Derivative Evaluate(const QuadState& s, const Eigen::Vector4d& command,
                      const Eigen::Vector3d& wind) const;

  mission::PlatformPhysics p_;
  Eigen::Matrix4d mix_;      // [T, tx, ty, tz] = mix_ * w^2
  Eigen::Matrix4d mix_inv_;
};

/// Roll, pitch, yaw (ZYX Euler angles, rad) of an attitude.
Eigen::Vector3d EulerOf(const Eigen::Quaterniond& q);
/// Attitude from roll, pitch, yaw (ZYX).
Eigen::Quaterniond FromEuler(const Eigen::Vector3d& rpy);

}  // namespace fleetmap::control_sim
