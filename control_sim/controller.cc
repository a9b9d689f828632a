#include "control_sim/controller.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <Eigen/Geometry>

#include "core/constants.h"
#include "control_sim/frenet_serret.h"
#include "control_sim/quadrotor.h"
#include "core/error.h"

namespace fleetmap::control_sim {
namespace {

constexpr double kMaxTiltRad = kMaxTiltDeg * std::numbers::pi / 180.0;
constexpr double kZeta = 0.9;
constexpr double kMaxRateRadps = 3.0;     // attitude rate limit
constexpr double kRateLoop = 3.0;         // rate loop / attitude loop bandwidth
constexpr double kMaxPathRateRadps = 1.5;     // FST set-point rates
constexpr double kMaxPathAccelRadps2 = 15.0;  // and their rate

Eigen::Vector3d ClampEach(const Eigen::Vector3d& v, double limit) {
  return v.cwiseMax(-limit).cwiseMin(limit);
}

Eigen::Vector3d ClampEach(const Eigen::Vector3d& v, const Eigen::Vector3d& limit) {
  return v.cwiseMax(-limit).cwiseMin(limit);
}


/// The rotation from the attitude `rpy` to `rpy_d`, as a rotation vector in
/// the body frame (what body rates would turn the body there); for small
/// angles it is rpy_d - rpy, the per-axis error of the seed's eqs. 7-12.
/// Euler-angle differences are not body rates once roll and pitch are
/// large, which coupled the axes in big manoeuvres.
Eigen::Vector3d AttitudeError(const Eigen::Vector3d& rpy_d, const Eigen::Vector3d& rpy) {
  const Eigen::AngleAxisd e(FromEuler(rpy).conjugate() * FromEuler(rpy_d));
  return e.angle() * e.axis();
}

/// Thrust and attitude that produce acceleration `a` (world) with yaw.
void AttitudeFor(const Eigen::Vector3d& a, double yaw, double mass, double* thrust,
                 Eigen::Vector3d* rpy) {
  Eigen::Vector3d f = mass * (a + Eigen::Vector3d(0, 0, kGravityMps2));
  f.z() = std::max(f.z(), 0.2 * mass * kGravityMps2);
  // Limit the tilt.
  const double horiz = f.head<2>().norm(), limit = f.z() * std::tan(kMaxTiltRad);
  if (horiz > limit) f.head<2>() *= limit / horiz;
  *thrust = f.norm();
  *rpy = EulerOf(Eigen::Quaterniond(BodyFrameFor(f.normalized(), yaw)));
}

/// The attitude set-point for acceleration `a`: roll and pitch that tilt
/// the thrust along it at the vehicle's present yaw, so that the thrust
/// points where the position loop wants even while the yaw lags (the yaw
/// has the least torque authority), and `yaw` as the yaw set-point.
void TiltFor(const Eigen::Vector3d& a, const Estimate& est, double yaw, double mass,
             double* thrust, Eigen::Vector3d* rpy) {
  AttitudeFor(a, est.rpy.z(), mass, thrust, rpy);
  rpy->z() = yaw;
}

/// Shared outer loop: PD + integral on position; `feedforward` adds the
/// reference acceleration.
class OuterLoop {
 public:
  OuterLoop(double mass, const GainOptions& g) : mass_(mass) {
    const double w = 2 * std::numbers::pi * g.position_hz;
    kp_ = w * w;
    kd_ = 2 * kZeta * w;
    ki_ = g.integral * w * w * w;
  }
  Eigen::Vector3d Acceleration(const Estimate& est, const Reference& r, double dt,
                               bool feedforward) {
    const Eigen::Vector3d ep = r.position - est.position;
    const Eigen::Vector3d ev = r.velocity - est.velocity;
    integral_ += ep * dt;
    // Anti-windup: the integral may cancel at most 5 m/s^2.
    if (ki_ > 0) {
      for (int i = 0; i < 3; ++i) integral_[i] = std::clamp(integral_[i], -5.0 / ki_, 5.0 / ki_);
    }
    Eigen::Vector3d a = kp_ * ep + kd_ * ev + ki_ * integral_;
    if (feedforward) a += r.acceleration;
    return a;
  }
  void Reset() { integral_.setZero(); }
  double mass() const { return mass_; }

 private:
  double mass_, kp_, kd_, ki_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

/// What both attitude laws share: the outer (position) loop, which tilts
/// the thrust towards the acceleration it asks for, the vehicle's inertia
/// and angular acceleration limit, and the attitude and rate loops' gains
/// (PID's k_att and k_rate, the backstepping's c1 and c2).
class TiltingController : public Controller {
 protected:
  TiltingController(const mission::PlatformPhysics& p, const GainOptions& g)
      : outer_(p.mass_kg, g), J_(p.inertia_kgm2),
        max_alpha_(Quadrotor(p).MaxAngularAcceleration()),
        k_att_(2 * std::numbers::pi * g.attitude_hz), k_rate_(kRateLoop * k_att_) {}
  /// The thrust and the attitude set point for the reference at `t`.
  void Tilt(double t, const Estimate& est, const ReferenceFn& ref, double dt, bool feedforward) {
    const Reference r = ref(t);
    TiltFor(outer_.Acceleration(est, r, dt, feedforward), est, r.yaw, outer_.mass(), &thrust_,
            &rpy_d_);
  }

  OuterLoop outer_;
  Eigen::Vector3d J_;
  Eigen::Vector3d max_alpha_;
  const double k_att_, k_rate_;
  double thrust_ = 0.0;
  Eigen::Vector3d rpy_d_ = Eigen::Vector3d::Zero();
};

/// Cascade PID; `feedforward` adds the reference's acceleration to its
/// position loop, as the backstepping controllers have ("pid_ff"), so that
/// Table A.1 can compare the attitude laws alone.
class PidController : public TiltingController {
 public:
  PidController(const mission::PlatformPhysics& p, const GainOptions& g, bool feedforward)
      : TiltingController(p, g), feedforward_(feedforward), ki_(g.integral * k_rate_ * k_att_) {}
  std::string name() const override { return feedforward_ ? "pid_ff" : "pid"; }
  void Outer(double t, const Estimate& est, const ReferenceFn& ref, double dt) override {
    Tilt(t, est, ref, dt, feedforward_);
  }
  // Cascade: attitude error -> rate set-point -> rate PI -> torque.
  void Attitude(const Estimate& est, double) override {
    rate_cmd_ = ClampEach(k_att_ * AttitudeError(rpy_d_, est.rpy), kMaxRateRadps);
  }
  Command Torque(const Estimate& est, double dt) override {
    const Eigen::Vector3d rate_err = rate_cmd_ - est.rates;
    const Eigen::Vector3d raw = k_rate_ * rate_err + ki_ * integral_;
    const Eigen::Vector3d alpha = ClampEach(raw, max_alpha_);
    // Anti-windup: integrate only on the axes the rotors are not saturating.
    for (int i = 0; i < 3; ++i) {
      if (alpha[i] == raw[i]) integral_[i] = std::clamp(integral_[i] + rate_err[i] * dt, -1.0, 1.0);
    }
    return {thrust_, J_.cwiseProduct(alpha)};
  }
  void Reset() override {
    outer_.Reset();
    integral_.setZero();
    rate_cmd_.setZero();
  }

 private:
  bool feedforward_;
  double ki_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_cmd_ = Eigen::Vector3d::Zero();
};

/// Seed eqs. 7-12 per axis: e1 = angle error, virtual rate
/// w_d = c1 e1 + angle_d' + lambda1 int(e1), e2 = w_d - w, torque
/// J (e1 (1 - c1^2 + lambda1) - c1 lambda1 int(e1) + e2 (c1 + c2) +
/// angle_d'') + w x J w, computed as J (w_d' + e1 + c2 e2) so that a rate
/// limit on w_d stays stable. Eq. 13 (FST): angle_d' and angle_d'' are the
/// body rates, and their rate, of the attitude the reference path itself
/// demands, from its Frenet-Serret frame, curvature and torsion
/// (frenet_serret.h): the rates from the path's jerk at t, their rate from
/// those at t - h and t + h. Without `fst` ("backstepping"), angle_d' and
/// angle_d'' are zero: the law alone.
class BacksteppingFstController : public TiltingController {
 public:
  BacksteppingFstController(const mission::PlatformPhysics& p, const GainOptions& g, bool fst)
      : TiltingController(p, g), fst_(fst), lambda_(g.integral * k_att_ * k_att_) {}
  std::string name() const override { return fst_ ? "backstepping_fst" : "backstepping"; }
  void Outer(double t, const Estimate& est, const ReferenceFn& ref, double dt) override {
    Tilt(t, est, ref, dt, true);
    if (!fst_) return;  // rate_d_ and accel_d_ stay zero
    const auto path_rates = [&](double at) {
      const Reference rk = ref(at);
      return SetPointOf(FrenetSerretOf(rk.velocity, rk.acceleration, rk.jerk), rk.yaw, 0.0)
          .body_rates;
    };
    constexpr double h = 0.05;
    rate_d_ = ClampEach(path_rates(t), kMaxPathRateRadps);
    accel_d_ = ClampEach((path_rates(t + h) - path_rates(t - h)) / (2 * h), kMaxPathAccelRadps2);
  }
  // The virtual rate w_d, the angle error e1 and w_d's rate at the law's
  // rate; the rate error e2 = w_d - w damped every physics step.
  void Attitude(const Estimate& est, double dt) override {
    const Eigen::Vector3d err = AttitudeError(rpy_d_, est.rpy);
    for (int i = 0; i < 3; ++i) {
      const double e1 = err[i];
      const double wd_raw = k_att_ * e1 + rate_d_[i] + lambda_ * chi_[i];
      wd_[i] = std::clamp(wd_raw, -kMaxRateRadps, kMaxRateRadps);
      // Anti-windup: integrate only while the virtual rate is not limited;
      // the integral may bias the rate by at most 0.5 rad/s.
      if (wd_[i] == wd_raw) {
        chi_[i] = std::clamp(chi_[i] + e1 * dt, -0.5 / std::max(lambda_, 1e-9),
                             0.5 / std::max(lambda_, 1e-9));
      }
      e1_[i] = e1;
      limited_[i] = wd_[i] != wd_raw;
    }
  }
  Command Torque(const Estimate& est, double) override {
    Eigen::Vector3d alpha;
    for (int i = 0; i < 3; ++i) {
      const double e2 = wd_[i] - est.rates[i];
      // w_d' = c1 e1' + angle_d'' + lambda e1 with e1' = angle_d' - w; the
      // law is J (w_d' + e1 + c2 e2), which expands to eq. 11. A saturated
      // virtual rate has no derivative.
      const double wd_dot =
          (limited_[i] ? 0.0 : k_att_ * (rate_d_[i] - est.rates[i]) + lambda_ * e1_[i]) + accel_d_[i];
      alpha[i] = std::clamp(wd_dot + e1_[i] + k_rate_ * e2, -max_alpha_[i], max_alpha_[i]);
    }
    const Eigen::Vector3d Jw = J_.cwiseProduct(est.rates);
    return {thrust_, J_.cwiseProduct(alpha) + est.rates.cross(Jw)};
  }
  void Reset() override {
    outer_.Reset();
    chi_.setZero();
    wd_.setZero();
    e1_.setZero();
    limited_.fill(false);
  }

 private:
  bool fst_;
  double lambda_;
  Eigen::Vector3d rate_d_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_d_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d chi_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wd_ = Eigen::Vector3d::Zero(), e1_ = Eigen::Vector3d::Zero();
  std::array<bool, 3> limited_{};
};

}  // namespace

double StrongestAirspeedHeldMps(const mission::PlatformPhysics& physics) {
  return physics.mass_kg * kGravityMps2 * std::tan(kMaxTiltRad) / physics.drag_coeff_nspm;
}

std::unique_ptr<Controller> MakeController(const std::string& name,
                                           const mission::PlatformPhysics& physics,
                                           const GainOptions& gains) {
  if (name == "pid" || name == "pid_ff") {
    return std::make_unique<PidController>(physics, gains, name == "pid_ff");
  }
  if (name == "backstepping" || name == "backstepping_fst") {
    return std::make_unique<BacksteppingFstController>(physics, gains, name == "backstepping_fst");
  }
  throw Error(ErrorSource::kSimulate, "unknown controller '" + name +
                                 "' (expected pid, pid_ff, backstepping or backstepping_fst)");
}

}  // namespace fleetmap::control_sim
