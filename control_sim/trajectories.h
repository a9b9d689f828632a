#pragma once
#include "control_sim/controller.h"

namespace fleetmap::control_sim {

/// A horizontal circle of `radius_m` around the origin at `altitude_m`,
/// flown counter-clockwise at `speed_mps` after a linear speed ramp of
/// `ramp_s` from rest at (radius, 0): the seed's Appendix A manoeuvre.
ReferenceFn CircleReference(double radius_m, double altitude_m, double speed_mps,
                            double ramp_s = 5.0);

/// Hold a point.
ReferenceFn HoldReference(const Eigen::Vector3d& point);

}  // namespace fleetmap::control_sim
