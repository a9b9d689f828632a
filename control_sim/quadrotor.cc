#include "control_sim/quadrotor.h"

#include <cmath>

#include "core/constants.h"

namespace fleetmap::control_sim {

Quadrotor::Quadrotor(const mission::PlatformPhysics& physics) : p_(physics) {
  const double kf = p_.thrust_coeff, l = p_.arm_m, km = p_.moment_coeff * kf;
  // Columns: rotors 1..4 (+x, +y, -x, -y); rows: thrust, roll, pitch, yaw.
  mix_ << kf, kf, kf, kf,         //
      0, kf * l, 0, -kf * l,      // roll: +y rotor lifts the left side
      -kf * l, 0, kf * l, 0,      // pitch: the -x rotor pitches the nose down
      km, -km, km, -km;           // yaw: 1, 3 clockwise push the body +z
  mix_inv_ = mix_.inverse();
}

Eigen::Vector4d Quadrotor::Mix(double thrust_n, const Eigen::Vector3d& torque) const {
  // Priorities, as real mixers have them: roll and pitch first, then yaw in
  // the headroom left, then collective thrust; each scaled down only when it
  // alone exceeds what the rotors can give.
  const double wmax2 = p_.max_rotor_speed_radps * p_.max_rotor_speed_radps;
  Eigen::Vector4d rp = mix_inv_ * Eigen::Vector4d(0.0, torque.x(), torque.y(), 0.0);
  const double span = rp.maxCoeff() - rp.minCoeff();
  if (span > wmax2) rp *= wmax2 / span;
  Eigen::Vector4d yaw = mix_inv_ * Eigen::Vector4d(0.0, 0.0, 0.0, torque.z());
  // The largest fraction of the yaw demand that fits beside roll/pitch.
  double f = 1.0;
  {
    auto fits = [&](double k) {
      const Eigen::Vector4d d = rp + k * yaw;
      return d.maxCoeff() - d.minCoeff() <= wmax2;
    };
    if (!fits(1.0)) {
      double a = 0.0, b = 1.0;
      for (int it = 0; it < 30; ++it) {
        const double m = 0.5 * (a + b);
        (fits(m) ? a : b) = m;
      }
      f = a;
    }
  }
  const Eigen::Vector4d d = rp + f * yaw;
  const double base = std::clamp(thrust_n / (4.0 * p_.thrust_coeff), -d.minCoeff(),
                                 wmax2 - d.maxCoeff());
  Eigen::Vector4d w;
  for (int i = 0; i < 4; ++i) w[i] = std::sqrt(std::clamp(base + d[i], 0.0, wmax2));
  return w;
}

Eigen::Vector3d Quadrotor::MaxAngularAcceleration() const {
  const double w2 = p_.max_rotor_speed_radps * p_.max_rotor_speed_radps;
  const double kf = p_.thrust_coeff;
  // Half the differential range around hover on each axis.
  const double roll = kf * p_.arm_m * w2 / 2;
  const double yaw = 2 * p_.moment_coeff * kf * w2 / 2;
  return Eigen::Vector3d(roll / p_.inertia_kgm2.x(), roll / p_.inertia_kgm2.y(),
                         yaw / p_.inertia_kgm2.z());
}

void Quadrotor::Forces(const Eigen::Vector4d& w, double* thrust_n, Eigen::Vector3d* torque) const {
  const Eigen::Vector4d f = mix_ * w.cwiseProduct(w);
  *thrust_n = f[0];
  *torque = f.tail<3>();
}

double Quadrotor::HoverRotorSpeed() const {
  return std::sqrt(p_.mass_kg * kGravityMps2 / (4.0 * p_.thrust_coeff));
}

Eigen::Vector3d Quadrotor::Acceleration(const QuadState& s, const Eigen::Vector3d& wind) const {
  double thrust = 0;
  Eigen::Vector3d torque;
  Forces(s.rotor_speed, &thrust, &torque);
  if (s.position.z() <= 0.0 && thrust < p_.mass_kg * kGravityMps2) {
    return Eigen::Vector3d::Zero();  // held by the ground
  }
  const Eigen::Vector3d f = s.attitude * Eigen::Vector3d(0, 0, thrust) -
                            p_.drag_coeff_nspm * (s.velocity - wind);
  return f / p_.mass_kg + Eigen::Vector3d(0, 0, -kGravityMps2);
}

Quadrotor::Derivative Quadrotor::Evaluate(const QuadState& s, const Eigen::Vector4d& command,
                                          const Eigen::Vector3d& wind) const {
  Derivative d;
  double thrust = 0;
  Eigen::Vector3d torque;
  Forces(s.rotor_speed, &thrust, &torque);
  d.dp = s.velocity;
  const Eigen::Vector3d f = s.attitude * Eigen::Vector3d(0, 0, thrust) -
                            p_.drag_coeff_nspm * (s.velocity - wind);
  d.dv = f / p_.mass_kg + Eigen::Vector3d(0, 0, -kGravityMps2);
  const Eigen::Quaterniond omega(0, s.rates.x(), s.rates.y(), s.rates.z());
  const Eigen::Quaterniond qdot = s.attitude * omega;
  d.dq = 0.5 * Eigen::Vector4d(qdot.w(), qdot.x(), qdot.y(), qdot.z());
  const Eigen::Vector3d& J = p_.inertia_kgm2;
  const Eigen::Vector3d Jw = J.cwiseProduct(s.rates);
  d.dw = (torque - s.rates.cross(Jw)).cwiseQuotient(J);
  for (int i = 0; i < 4; ++i) {
    const double tau = command[i] > s.rotor_speed[i] ? p_.motor_time_up_s : p_.motor_time_down_s;
    d.drotor[i] = (command[i] - s.rotor_speed[i]) / tau;
  }
  return d;
}

void Quadrotor::Step(QuadState* state, const Eigen::Vector4d& command,
                     const Eigen::Vector3d& wind, double dt) const {
  auto add = [](const QuadState& s, const Derivative& d, double h) {
    QuadState o = s;
    o.position += h * d.dp;
    o.velocity += h * d.dv;
    Eigen::Vector4d q(s.attitude.w(), s.attitude.x(), s.attitude.y(), s.attitude.z());
    q += h * d.dq;
    o.attitude = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    o.rates += h * d.dw;
    o.rotor_speed += h * d.drotor;
    return o;
  };
  const Derivative k1 = Evaluate(*state, command, wind);
  const Derivative k2 = Evaluate(add(*state, k1, dt / 2), command, wind);
  const Derivative k3 = Evaluate(add(*state, k2, dt / 2), command, wind);
  const Derivative k4 = Evaluate(add(*state, k3, dt), command, wind);
  Derivative sum;
  sum.dp = (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp) / 6;
  sum.dv = (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv) / 6;
  sum.dq = (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq) / 6;
  sum.dw = (k1.dw + 2 * k2.dw + 2 * k3.dw + k4.dw) / 6;
  sum.drotor = (k1.drotor + 2 * k2.drotor + 2 * k3.drotor + k4.drotor) / 6;
  *state = add(*state, sum, dt);
  for (int i = 0; i < 4; ++i) {
    state->rotor_speed[i] = std::clamp(state->rotor_speed[i], 0.0, p_.max_rotor_speed_radps);
  }
  // The ground: below lift-off thrust the vehicle sits level on its legs.
  if (state->position.z() <= 0.0) {
    state->position.z() = 0.0;
    double thrust = 0;
    Eigen::Vector3d torque;
    Forces(state->rotor_speed, &thrust, &torque);
    if (thrust < p_.mass_kg * kGravityMps2 || state->velocity.z() < 0) {
      state->velocity.setZero();
      state->rates.setZero();
      const double yaw = EulerOf(state->attitude).z();
      state->attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    }
  }
}

Eigen::Vector3d EulerOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Quaterniond FromEuler(const Eigen::Vector3d& rpy) {
  return Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
}

}  // namespace fleetmap::control_sim
