#pragma once
#include <Eigen/Core>
#include <random>

#include "control_sim/quadrotor.h"
#include "control_sim/simulation_options.h"

namespace fleetmap::control_sim {

/// What the autopilot believes: the controller sees only this.
struct Estimate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< ENU, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       ///< roll, pitch, yaw, rad
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();     ///< body rates, rad/s
};

/// The last raw GPS fix and AHRS attitude: what a photo's geotag records.
struct RawReadings {
  Eigen::Vector3d gps_position = Eigen::Vector3d::Zero();  ///< ENU, m
  double gps_time_s = -1.0;
  double baro_altitude_m = 0.0;
  Eigen::Vector3d ahrs_rpy = Eigen::Vector3d::Zero();
  /// The accelerometer's last reading rotated to ENU with the AHRS
  /// attitude, gravity removed, m/s^2: what the filter integrates.
  Eigen::Vector3d accel_enu_mps2 = Eigen::Vector3d::Zero();
};

/// IMU (gyro, accelerometer, AHRS attitude) at imu_rate_hz, GPS at
/// gps_rate_hz with a Gauss-Markov error (sigma, correlation time),
/// barometer at baro_rate_hz; a Kalman filter per axis fuses the
/// accelerometer (prediction) with GPS (x, y) and barometer (z).
class SensorSuite {
 public:
  SensorSuite(const SimulationOptions& options, unsigned seed);
  /// Samples whatever sensor is due at time t and updates the estimate.
  void Update(double t_s, const QuadState& truth, const Eigen::Vector3d& accel_world);
  /// Starts the filter at a known state (on the ground before take-off).
  void Initialise(const QuadState& truth);
  const Estimate& estimate() const { return est_; }
  const RawReadings& raw() const { return raw_; }

 private:
  struct AxisFilter {
    Eigen::Vector2d x = Eigen::Vector2d::Zero();  // position, velocity
    Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
    void Predict(double accel, double dt, double accel_var);
    void Correct(double z, double var);
  };
  double Noise(double sigma) { return sigma * normal_(rng_); }
  /// Three draws, x then y then z: in one expression, as the arguments of
  /// Vector3d(...), the order would be the compiler's (GCC and clang differ).
  Eigen::Vector3d Noise3(double sigma) {
    const double x = Noise(sigma);
    const double y = Noise(sigma);
    return {x, y, Noise(sigma)};
  }

  SimulationOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  AxisFilter axis_[3];
  Estimate est_;
  RawReadings raw_;
  Eigen::Vector3d gps_error_ = Eigen::Vector3d::Zero();
  double next_imu_ = 0.0, next_gps_ = 0.0, next_baro_ = 0.0, last_imu_ = 0.0;
};

}  // namespace fleetmap::control_sim
