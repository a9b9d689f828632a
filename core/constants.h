#pragma once
// Physical and mathematical constants, each written once. Pi is
// std::numbers::pi everywhere.
#include <numbers>

namespace fleetmap {

/// Standard gravity, m/s² (the simulator's and the platforms' weight).
inline constexpr double kGravityMps2 = 9.81;

/// Degrees in a radian, and radians in a degree.
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace fleetmap
