#include "control_sim/frenet_serret.h"

#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/Geometry>

#include "control_sim/quadrotor.h"
#include "control_sim/trajectories.h"

namespace fleetmap::control_sim {
namespace {

/// A helix of radius r rising 2 pi b per turn at angular rate w:
/// curvature r / (r^2 + b^2), torsion b / (r^2 + b^2).
struct Helix {
  double r = 12.0, b = 3.0, w = 0.4;
  Eigen::Vector3d Velocity(double t) const {
    return {-r * w * std::sin(w * t), r * w * std::cos(w * t), b * w};
  }
  Eigen::Vector3d Acceleration(double t) const {
    return {-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), 0};
  }
  Eigen::Vector3d Jerk(double t) const {
    return {r * w * w * w * std::sin(w * t), -r * w * w * w * std::cos(w * t), 0};
  }
};

TEST(FrenetSerret, AHelixHasItsCurvatureAndTorsion) {
  const Helix h;
  for (double t : {0.0, 1.3, 7.9}) {
    const FrenetSerret f = FrenetSerretOf(h.Velocity(t), h.Acceleration(t), h.Jerk(t));
    EXPECT_NEAR(f.curvature_per_m, h.r / (h.r * h.r + h.b * h.b), 1e-12);
    EXPECT_NEAR(f.torsion_per_m, h.b / (h.r * h.r + h.b * h.b), 1e-12);
    EXPECT_NEAR(f.speed_mps, h.w * std::hypot(h.r, h.b), 1e-12);
    // The normal points at the axis; the frame is right-handed.
    EXPECT_NEAR(f.normal.dot(Eigen::Vector3d(-std::cos(h.w * t), -std::sin(h.w * t), 0)), 1.0, 1e-12);
    EXPECT_NEAR(f.tangent.cross(f.normal).dot(f.binormal), 1.0, 1e-12);
    // The jerk's binormal part is curvature x torsion x speed^3, and the
    // frame gives back a and j.
    EXPECT_NEAR(f.jerk_tnb.z(), f.curvature_per_m * f.torsion_per_m * std::pow(f.speed_mps, 3), 1e-9);
    EXPECT_LT((f.Acceleration() - h.Acceleration(t)).norm(), 1e-12);
    EXPECT_LT((f.Jerk() - h.Jerk(t)).norm(), 1e-12);
    // dT/dt = speed curvature N, and the Darboux vector turns the frame.
    const double dt = 1e-5;
    const FrenetSerret g = FrenetSerretOf(h.Velocity(t + dt), h.Acceleration(t + dt), h.Jerk(t + dt));
    const Eigen::Vector3d dT = (g.tangent - f.tangent) / dt, dB = (g.binormal - f.binormal) / dt;
    EXPECT_LT((dT - f.Darboux().cross(f.tangent)).norm(), 1e-4);
    EXPECT_LT((dB - f.Darboux().cross(f.binormal)).norm(), 1e-4);
  }
}

TEST(FrenetSerret, AStraightLineHasNoCurvatureAndAFrameAllTheSame) {
  const FrenetSerret f = FrenetSerretOf({3, 4, 0}, {0.6, 0.8, 0}, {0, 0, 0});
  EXPECT_EQ(f.curvature_per_m, 0.0);
  EXPECT_EQ(f.torsion_per_m, 0.0);
  EXPECT_NEAR(f.speed_rate_mps2, 1.0, 1e-12);
  EXPECT_NEAR(f.tangent.cross(f.normal).dot(f.binormal), 1.0, 1e-12);
  const FrenetSerret rest = FrenetSerretOf({0, 0, 0}, {0, 0, 0}, {0, 0, 0});
  EXPECT_NEAR(rest.tangent.cross(rest.normal).dot(rest.binormal), 1.0, 1e-12);
  const AttitudeSetPoint s = SetPointOf(rest, 0.5, 0.0);
  EXPECT_LT((s.rpy - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-12);
  EXPECT_LT(s.body_rates.norm(), 1e-12);
}

// The set-point's body rates are the rates at which the attitude the path
// demands turns: compared with that attitude differenced over time, on the
// seed's circle while its speed ramps up (rates change) and after.
TEST(FrenetSerret, TheSetPointRatesTurnTheDemandedAttitude) {
  const ReferenceFn circle = CircleReference(25, 20, 10, 5.0);
  const auto set_point = [&](double t) {
    const Reference r = circle(t);
    return SetPointOf(FrenetSerretOf(r.velocity, r.acceleration, r.jerk), r.yaw, 0.0);
  };
  for (double t : {2.0, 3.5, 12.0}) {
    const double dt = 1e-5;
    const AttitudeSetPoint a = set_point(t), b = set_point(t + dt);
    const Eigen::AngleAxisd turn(a.rotation.transpose() * b.rotation);
    const Eigen::Vector3d rates = turn.angle() * turn.axis() / dt;
    EXPECT_LT((rates - a.body_rates).norm(), 1e-4 + 1e-3 * rates.norm()) << "t " << t;
    EXPECT_GT(a.body_rates.norm(), 0.05) << "a bank that turns with the circle, t " << t;
  }
}

/// Eq. 13 as the seed writes it: the roll, pitch and yaw of the rotation
/// matrix of the path's Frenet-Serret frame (T, N, B as the body's x, y,
/// z): phi = atan2(R32, R33), theta = -asin(R31), psi = atan2(R21, R11).
Eigen::Vector3d EquationThirteenAngles(const FrenetSerret& f) {
  Eigen::Matrix3d r;
  r << f.tangent, f.normal, f.binormal;
  return EulerOf(Eigen::Quaterniond(r));
}

// Issue 38: is eq. 13's attitude, the Frenet-Serret frame's, what a
// multirotor must fly? Two helices of one radius and turn rate, one level
// (no torsion) and one climbing 3 m a radian: the same acceleration and
// jerk, so the same thrust direction and its rate. The flatness set point
// says so, and its rates turn its attitude as the path does on the twisted
// helix too; eq. 13's frame tilts the vehicle by the helix's pitch, 14
// degrees, for a climb at constant speed that needs no tilt at all.
TEST(FrenetSerret, TorsionTurnsTheSetPointOnlyThroughTheJerkAndEquationThirteensFrameDoesNot) {
  Helix level, climbing;
  level.b = 0.0;
  for (double t : {0.0, 2.1, 6.5}) {
    const FrenetSerret fl = FrenetSerretOf(level.Velocity(t), level.Acceleration(t), level.Jerk(t));
    const FrenetSerret fc =
        FrenetSerretOf(climbing.Velocity(t), climbing.Acceleration(t), climbing.Jerk(t));
    ASSERT_EQ(fl.torsion_per_m, 0.0);
    ASSERT_GT(fc.torsion_per_m, 0.01);
    const AttitudeSetPoint sl = SetPointOf(fl, 0.3, 0.0), sc = SetPointOf(fc, 0.3, 0.0);
    EXPECT_LT((sl.rpy - sc.rpy).norm(), 1e-12) << "t " << t;
    EXPECT_LT((sl.body_rates - sc.body_rates).norm(), 1e-12) << "t " << t;
    // The flatness rates are the demanded attitude's, differenced.
    const double dt = 1e-5;
    const FrenetSerret next =
        FrenetSerretOf(climbing.Velocity(t + dt), climbing.Acceleration(t + dt), climbing.Jerk(t + dt));
    const Eigen::AngleAxisd turn(sc.rotation.transpose() * SetPointOf(next, 0.3, 0.0).rotation);
    EXPECT_LT((turn.angle() * turn.axis() / dt - sc.body_rates).norm(), 1e-4) << "t " << t;
    // Eq. 13's frame: level on the level helix, tilted by atan(b / r) on
    // the climbing one, whose thrust must point where the level one's does.
    const auto tilt = [](const Eigen::Vector3d& rpy) {
      return std::acos(std::cos(rpy.x()) * std::cos(rpy.y()));
    };
    EXPECT_NEAR(tilt(EquationThirteenAngles(fl)), 0.0, 1e-9);
    EXPECT_NEAR(tilt(EquationThirteenAngles(fc)), std::atan(climbing.b / climbing.r), 1e-9);
  }
}

}  // namespace
}  // namespace fleetmap::control_sim
