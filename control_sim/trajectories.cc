#include "control_sim/trajectories.h"

#include <cmath>

namespace fleetmap::control_sim {

ReferenceFn CircleReference(double radius_m, double altitude_m, double speed_mps,
                            double ramp_s) {
  const double w = speed_mps / radius_m;
  return [=](double t) {
    Reference r;
    const double tt = std::max(t, 0.0);
    const bool ramping = tt < ramp_s;
    const double phase = ramping ? 0.5 * w * tt * tt / ramp_s : w * (tt - ramp_s / 2);
    const double rate = ramping ? w * tt / ramp_s : w;
    const double rate_dot = ramping && t >= 0 ? w / ramp_s : 0.0;
    const double c = std::cos(phase), s = std::sin(phase), R = radius_m;
    r.position = Eigen::Vector3d(R * c, R * s, altitude_m);
    r.velocity = Eigen::Vector3d(-R * rate * s, R * rate * c, 0);
    r.acceleration = Eigen::Vector3d(-R * rate * rate * c - R * rate_dot * s,
                                     -R * rate * rate * s + R * rate_dot * c, 0);
    // The phase's third derivative is 0: j = 3 R rate rate' (-c, -s) + R rate^3 (s, -c).
    r.jerk = Eigen::Vector3d(-3 * R * rate * rate_dot * c + R * rate * rate * rate * s,
                             -3 * R * rate * rate_dot * s - R * rate * rate * rate * c, 0);
    return r;
  };
}

ReferenceFn HoldReference(const Eigen::Vector3d& point) {
  return [point](double) {
    Reference r;
    r.position = point;
    return r;
  };
}

}  // namespace fleetmap::control_sim
