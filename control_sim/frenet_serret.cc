#include "control_sim/frenet_serret.h"

#include "core/constants.h"
#include "control_sim/quadrotor.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>

namespace fleetmap::control_sim {
namespace {

constexpr double kTiny = 1e-9;

/// Any unit vector perpendicular to the unit vector `t`.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& t) {
  const Eigen::Vector3d axis =
      std::abs(t.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  return axis.cross(t).normalized();
}

/// The part of `x` perpendicular to the unit vector `t`, if not negligible.
bool PerpendicularPart(const Eigen::Vector3d& x, const Eigen::Vector3d& t, Eigen::Vector3d* out) {
  const Eigen::Vector3d p = x - x.dot(t) * t;
  if (p.norm() <= kTiny * std::max(1.0, x.norm())) return false;
  *out = p.normalized();
  return true;
}

}  // namespace

Eigen::Vector3d FrenetSerret::Acceleration() const {
  return speed_rate_mps2 * tangent + curvature_per_m * speed_mps * speed_mps * normal;
}

Eigen::Vector3d FrenetSerret::Jerk() const {
  return jerk_tnb.x() * tangent + jerk_tnb.y() * normal + jerk_tnb.z() * binormal;
}

Eigen::Vector3d FrenetSerret::Darboux() const {
  return speed_mps * (torsion_per_m * tangent + curvature_per_m * binormal);
}

FrenetSerret FrenetSerretOf(const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& j) {
  FrenetSerret f;
  f.speed_mps = v.norm();
  if (f.speed_mps > kTiny) {
    f.tangent = v / f.speed_mps;
  } else if (a.norm() > kTiny) {
    f.tangent = a.normalized();  // from rest, the path leaves along a
  } else if (j.norm() > kTiny) {
    f.tangent = j.normalized();
  }
  const Eigen::Vector3d vxa = v.cross(a);
  const double vxa2 = vxa.squaredNorm();
  if (f.speed_mps > kTiny && std::sqrt(vxa2) > kTiny * std::max(1.0, f.speed_mps * a.norm())) {
    f.binormal = vxa.normalized();
    f.normal = f.binormal.cross(f.tangent);
    f.curvature_per_m = std::sqrt(vxa2) / (f.speed_mps * f.speed_mps * f.speed_mps);
    f.torsion_per_m = vxa.dot(j) / vxa2;
  } else {
    // Straight here: the normal is where the path will bend, if it does.
    if (!PerpendicularPart(a, f.tangent, &f.normal) && !PerpendicularPart(j, f.tangent, &f.normal)) {
      f.normal = Perpendicular(f.tangent);
    }
    f.binormal = f.tangent.cross(f.normal);
  }
  f.speed_rate_mps2 = a.dot(f.tangent);
  f.jerk_tnb = Eigen::Vector3d(j.dot(f.tangent), j.dot(f.normal), j.dot(f.binormal));
  return f;
}

Eigen::Matrix3d BodyFrameFor(const Eigen::Vector3d& z_body, double yaw) {
  const Eigen::Vector3d xc(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d yb = z_body.cross(xc).normalized();
  Eigen::Matrix3d R;
  R << yb.cross(z_body), yb, z_body;
  return R;
}

AttitudeSetPoint SetPointOf(const FrenetSerret& path, double yaw, double yaw_rate) {
  AttitudeSetPoint s;
  Eigen::Vector3d thrust = path.Acceleration() + Eigen::Vector3d(0, 0, kGravityMps2);
  thrust.z() = std::max(thrust.z(), 0.2 * kGravityMps2);
  const double thrust_norm = thrust.norm();
  s.rotation = BodyFrameFor(thrust / thrust_norm, yaw);
  s.rpy = EulerOf(Eigen::Quaterniond(s.rotation));
  const Eigen::Vector3d xb = s.rotation.col(0), yb = s.rotation.col(1), zb = s.rotation.col(2);
  // The thrust direction's rate, from the jerk: (I - z z^T) j / |a + g|.
  const Eigen::Vector3d j = path.Jerk();
  const Eigen::Vector3d h = (j - zb.dot(j) * zb) / thrust_norm;
  // The yaw rate: the heading axis x_c turns the body's y = z x x_c / |.|,
  // and r = x_b' . y_b = -x_b . (z x x_c)' / |z x x_c|.
  const Eigen::Vector3d xc(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d xc_rate = yaw_rate * Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0);
  const Eigen::Vector3d n_rate = h.cross(xc) + zb.cross(xc_rate);
  s.body_rates = Eigen::Vector3d(-h.dot(yb), h.dot(xb), -xb.dot(n_rate) / zb.cross(xc).norm());
  return s;
}

}  // namespace fleetmap::control_sim
