#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "control_sim/battery.h"
#include "control_sim/controller.h"
#include "control_sim/quadrotor.h"
#include "control_sim/sensors.h"
#include "control_sim/simulation_options.h"
#include "control_sim/wind.h"

namespace fleetmap::control_sim {

/// A straight segment from a to b on a trapezoidal speed profile, starting
/// at t0; a hold keeps b.
struct Segment {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double t0 = 0.0;
  double vmax = 1.0, amax = 1.0;
  double yaw = 0.0;

  double Duration() const;
  Reference At(double t) const;

 private:
  static constexpr double kCornerS = 0.1;
  /// Distance, speed and acceleration along the segment at time t.
  void Profile(double t, double* s, double* v, double* acc) const;
};

/// One vehicle in the loop: model, wind, sensors, controller, battery.
class VehicleLoop {
 public:
  VehicleLoop(const mission::PlatformPhysics& physics, const SimulationOptions& o,
              unsigned seed, const Eigen::Vector3d& start, bool airborne = false,
              double yaw = 0.0);

  /// Advances one physics step following `ref`.
  void Step(double t, const ReferenceFn& ref);
  /// Sitting on the ground, motors off.
  void Idle(double t);
  /// A fresh battery (a swap on the ground).
  void SwapBattery() { battery_ = Battery(physics_.battery_wh); }
  /// NaN, a tilt beyond 80 degrees or a runaway: why the loop has diverged
  /// ("" when it has not).
  std::string Diverged(const Eigen::Vector3d& reference) const;

  const QuadState& state() const { return state_; }
  const Estimate& estimate() const { return sensors_.estimate(); }
  const RawReadings& raw() const { return sensors_.raw(); }
  const Eigen::Vector3d& wind() const { return wind_now_; }
  double power_w() const { return power_w_; }
  const Battery& battery() const { return battery_; }
  double dt() const { return dt_; }
  /// The speed of the air past the vehicle, m/s.
  double AirspeedMps() const { return (state_.velocity - wind_now_).norm(); }

 private:
  SimulationOptions o_;
  mission::PlatformPhysics physics_;
  Quadrotor quad_;
  std::unique_ptr<WindModel> wind_;
  SensorSuite sensors_;
  std::unique_ptr<Controller> controller_;
  Battery battery_;
  QuadState state_;
  Eigen::Vector3d wind_now_ = Eigen::Vector3d::Zero();
  double dt_, control_period_, next_control_ = 0.0, power_w_ = 0.0;
  double attitude_period_, next_attitude_ = 0.0;
  Command command_;
};

}  // namespace fleetmap::control_sim
