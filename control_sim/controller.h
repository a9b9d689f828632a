#pragma once
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control_sim/sensors.h"
#include "control_sim/simulation_options.h"
#include "mission/platform.h"

namespace fleetmap::control_sim {

/// Where the vehicle should be at a time (ENU, m, m/s, m/s^2; yaw in rad).
struct Reference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();  ///< m/s^3; 0 where it is an impulse
  double yaw = 0.0;
};
/// The reference as a function of time: controllers may look ahead.
using ReferenceFn = std::function<Reference(double t_s)>;

/// Thrust and body torques for the mixer.
struct Command {
  double thrust_n = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/// A flight controller (one strategy interface, docs/architecture.md). The outer loop
/// (position -> thrust and desired attitude) runs at control_rate_hz; the
/// attitude law (attitude error -> the body rates to turn at, and their
/// rate) at attitude_rate_hz, the seed's 30 Hz on the high-level processor;
/// the rate damping (those rates -> torques) at the physics rate, as the
/// AscTec's low-level processor does at 1 kHz.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  virtual void Outer(double t_s, const Estimate& est, const ReferenceFn& ref, double dt) = 0;
  /// The attitude law, every `dt`.
  virtual void Attitude(const Estimate& est, double dt) = 0;
  /// The torques for the rates the attitude law last asked, every physics
  /// step `dt`.
  virtual Command Torque(const Estimate& est, double dt) = 0;
  /// Forget integral states (after landing).
  virtual void Reset() = 0;
};

/// The tilt the controllers allow (every one shares the outer loop's limit).
inline constexpr double kMaxTiltDeg = 35.0;

/// The strongest airspeed the platform can hold level at the tilt limit:
/// its weight times tan(kMaxTiltDeg) against its body drag. A wind plus the
/// speed it must make into it above this cannot be flown (the controller
/// diverges).
double StrongestAirspeedHeldMps(const mission::PlatformPhysics& physics);

/// One of ControllerNames() (simulation_options.h).
std::unique_ptr<Controller> MakeController(const std::string& name,
                                           const mission::PlatformPhysics& physics,
                                           const GainOptions& gains);

}  // namespace fleetmap::control_sim
