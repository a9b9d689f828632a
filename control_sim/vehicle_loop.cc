#include "control_sim/vehicle_loop.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mission/flight_plan.h"
#include "core/text_format.h"

namespace fleetmap::control_sim {

using Eigen::Vector3d;

double Segment::Duration() const { return mission::TrapezoidTimeS((b - a).norm(), vmax, amax); }

void Segment::Profile(double t, double* s, double* v, double* acc) const {
  const double d = (b - a).norm();
  const double T = Duration();
  const double tau = std::clamp(t - t0, 0.0, T);
  double ta = vmax / amax, v_peak = vmax;
  if (amax * ta * ta >= d) {
    ta = T / 2;
    v_peak = amax * ta;
  }
  if (tau < ta) {
    *s = 0.5 * amax * tau * tau;
    *v = amax * tau;
    *acc = amax;
  } else if (tau < T - ta) {
    *s = 0.5 * amax * ta * ta + v_peak * (tau - ta);
    *v = v_peak;
    *acc = 0;
  } else {
    const double rem = T - tau;
    *s = d - 0.5 * amax * rem * rem;
    *v = amax * rem;
    *acc = -amax;
  }
  if (t - t0 <= 0 || t - t0 >= T) *acc = 0;
}

Reference Segment::At(double t) const {
  Reference r;
  r.yaw = yaw;
  const double d = (b - a).norm();
  if (d < 1e-9) {
    r.position = b;
    return r;
  }
  const Vector3d u = (b - a) / d;
  double s, v, acc;
  Profile(t, &s, &v, &acc);
  r.position = a + s * u;
  r.velocity = v * u;
  r.acceleration = acc * u;
  // The trapezoid's jerk is an impulse at each corner: spread over
  // +-kCornerS, as a jerk-limited profile would have it.
  double s0, v0, a0, s1, v1, a1;
  Profile(t - kCornerS, &s0, &v0, &a0);
  Profile(t + kCornerS, &s1, &v1, &a1);
  r.jerk = (a1 - a0) / (2 * kCornerS) * u;
  return r;
}

VehicleLoop::VehicleLoop(const mission::PlatformPhysics& physics, const SimulationOptions& o,
                         unsigned seed, const Vector3d& start, bool airborne, double yaw)
    : o_(o),
      physics_(physics),
      quad_(physics),
      wind_(MakeWind(o.wind, seed * 7919u + 1)),
      sensors_(o, seed * 104729u + 3),
      controller_(MakeController(o.controller, physics, o.gains)),
      battery_(physics.battery_wh),
      dt_(1.0 / o.physics_rate_hz),
      control_period_(1.0 / o.control_rate_hz),
      attitude_period_(o.attitude_rate_hz > 0 ? 1.0 / o.attitude_rate_hz : 0.0) {
  state_.position = start;
  state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()));
  state_.rotor_speed.setConstant(airborne ? quad_.HoverRotorSpeed() : 0.0);
  sensors_.Initialise(state_);
}

void VehicleLoop::Step(double t, const ReferenceFn& ref) {
  wind_now_ = wind_->Step(state_.position, state_.velocity, dt_);
  const Vector3d accel = quad_.Acceleration(state_, wind_now_);
  sensors_.Update(t, state_, accel);
  if (t + 1e-12 >= next_control_) {
    next_control_ = t + control_period_;
    controller_->Outer(t, sensors_.estimate(), ref, control_period_);
  }
  if (t + 1e-12 >= next_attitude_) {
    const double period = attitude_period_ > 0 ? attitude_period_ : dt_;
    next_attitude_ = t + period;
    controller_->Attitude(sensors_.estimate(), period);
  }
  command_ = controller_->Torque(sensors_.estimate(), dt_);
  const Eigen::Vector4d w = quad_.Mix(command_.thrust_n, command_.torque);
  quad_.Step(&state_, w, wind_now_, dt_);
  double thrust = 0;
  Vector3d torque;
  quad_.Forces(state_.rotor_speed, &thrust, &torque);
  power_w_ = PowerW(quad_.physics(), thrust, AirspeedMps(), state_.velocity.z());
  battery_.Drain(power_w_, dt_);
}

void VehicleLoop::Idle(double t) {
  state_.velocity.setZero();
  state_.rates.setZero();
  state_.rotor_speed.setZero();
  state_.position.z() = 0.0;
  wind_now_ = wind_->Step(state_.position, state_.velocity, dt_);
  sensors_.Initialise(state_);
  controller_->Reset();
  next_control_ = next_attitude_ = t;
  power_w_ = 0.0;
}

std::string VehicleLoop::Diverged(const Vector3d& reference) const {
  if (!state_.position.allFinite() || !state_.velocity.allFinite() ||
      !state_.attitude.coeffs().allFinite()) {
    return "the state is not a number";
  }
  const Vector3d rpy = EulerOf(state_.attitude);
  const double tilt =
      std::acos(std::clamp((state_.attitude * Vector3d::UnitZ()).z(), -1.0, 1.0));
  if (tilt > 80.0 * std::numbers::pi / 180.0) {
    return "tilt " + Fixed(tilt * 180 / std::numbers::pi, 0) + " deg (roll " +
           Fixed(rpy.x() * 180 / std::numbers::pi, 0) + ", pitch " +
           Fixed(rpy.y() * 180 / std::numbers::pi, 0) + ")";
  }
  const double err = (state_.position - reference).norm();
  if (err > 100.0) return "tracking error " + Fixed(err, 0) + " m";
  return "";
}

}  // namespace fleetmap::control_sim
