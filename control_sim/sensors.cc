#include "control_sim/sensors.h"

#include <cmath>
#include <numbers>

#include "core/constants.h"

namespace fleetmap::control_sim {
SensorSuite::SensorSuite(const SimulationOptions& options, unsigned seed)
    : o_(options), rng_(seed) {}

void SensorSuite::AxisFilter::Predict(double accel, double dt, double accel_var) {
  Eigen::Matrix2d F;
  F << 1, dt, 0, 1;
  x = F * x + Eigen::Vector2d(0.5 * dt * dt, dt) * accel;
  Eigen::Matrix2d Q;
  Q << dt * dt * dt * dt / 4, dt * dt * dt / 2, dt * dt * dt / 2, dt * dt;
  P = F * P * F.transpose() + Q * accel_var;
}

void SensorSuite::AxisFilter::Correct(double z, double var) {
  const double s = P(0, 0) + var;
  const Eigen::Vector2d k = P.col(0) / s;
  x += k * (z - x[0]);
  P = (Eigen::Matrix2d::Identity() - k * Eigen::RowVector2d(1, 0)) * P;
}

void SensorSuite::Initialise(const QuadState& truth) {
  for (int i = 0; i < 3; ++i) {
    axis_[i].x = Eigen::Vector2d(truth.position[i], truth.velocity[i]);
    axis_[i].P = Eigen::Matrix2d::Identity() * 0.01;
  }
  est_.position = truth.position;
  est_.velocity = truth.velocity;
  est_.rpy = EulerOf(truth.attitude);
  est_.rates = truth.rates;
  raw_.gps_position = truth.position;
  raw_.ahrs_rpy = est_.rpy;
}

void SensorSuite::Update(double t_s, const QuadState& truth, const Eigen::Vector3d& accel_world) {
  const SensorOptions& n = o_.sensors;
  if (n.ideal) {
    est_.position = truth.position;
    est_.velocity = truth.velocity;
    est_.rpy = EulerOf(truth.attitude);
    est_.rates = truth.rates;
    raw_.gps_position = truth.position;
    raw_.gps_time_s = t_s;
    raw_.baro_altitude_m = truth.position.z();
    raw_.ahrs_rpy = est_.rpy;
    raw_.accel_enu_mps2 = accel_world;
    return;
  }
  const double deg = std::numbers::pi / 180.0;
  if (t_s + 1e-12 >= next_imu_) {
    const double dt = std::max(1e-4, t_s - last_imu_);
    last_imu_ = t_s;
    next_imu_ = t_s + 1.0 / o_.imu_rate_hz;
    // AHRS: attitude and rates with noise.
    est_.rpy = EulerOf(truth.attitude) + Noise3(n.attitude_sigma_deg) * deg;
    est_.rates = truth.rates + Noise3(n.gyro_sigma_dps) * deg;
    raw_.ahrs_rpy = est_.rpy;
    // Accelerometer: the specific force in the body frame (the true
    // attitude), with noise, rotated to ENU with the measured attitude, so
    // that an attitude error tilts gravity into the horizontal.
    const Eigen::Vector3d g(0, 0, kGravityMps2);
    const Eigen::Vector3d specific_body =
        truth.attitude.conjugate() * (accel_world + g) + Noise3(n.accel_sigma_mps2);
    const Eigen::Vector3d accel_measured = FromEuler(est_.rpy) * specific_body - g;
    raw_.accel_enu_mps2 = accel_measured;
    const double tilt_mps2 = kGravityMps2 * n.attitude_sigma_deg * deg;
    const double accel_var =
        std::pow(std::max(n.accel_sigma_mps2, 0.05), 2) + tilt_mps2 * tilt_mps2 + 0.1;
    for (int i = 0; i < 3; ++i) axis_[i].Predict(accel_measured[i], dt, accel_var);
  }
  if (t_s + 1e-12 >= next_gps_) {
    next_gps_ = t_s + 1.0 / o_.gps_rate_hz;
    const double dt = 1.0 / o_.gps_rate_hz;
    const double phi = std::exp(-dt / n.gps_correlation_s);
    const double s = std::sqrt(1 - phi * phi);
    gps_error_.x() = phi * gps_error_.x() + s * Noise(n.gps_sigma_m);
    gps_error_.y() = phi * gps_error_.y() + s * Noise(n.gps_sigma_m);
    gps_error_.z() = phi * gps_error_.z() + s * Noise(n.gps_vertical_sigma_m);
    raw_.gps_position = truth.position + gps_error_;
    raw_.gps_time_s = t_s;
    const double var = std::max(1e-4, n.gps_sigma_m * n.gps_sigma_m);
    axis_[0].Correct(raw_.gps_position.x(), var);
    axis_[1].Correct(raw_.gps_position.y(), var);
  }
  if (t_s + 1e-12 >= next_baro_) {
    next_baro_ = t_s + 1.0 / o_.baro_rate_hz;
    raw_.baro_altitude_m = truth.position.z() + Noise(n.baro_sigma_m);
    axis_[2].Correct(raw_.baro_altitude_m, std::max(1e-4, n.baro_sigma_m * n.baro_sigma_m));
  }
  for (int i = 0; i < 3; ++i) {
    est_.position[i] = axis_[i].x[0];
    est_.velocity[i] = axis_[i].x[1];
  }
}

}  // namespace fleetmap::control_sim
