#pragma once
#include <string>
#include <vector>

#include "control_sim/flight.h"
#include "mission/platform.h"

namespace fleetmap::control_sim {

/// Table A.1's flight (seed, App. A): a circle at an altitude in a wind
/// from the west, ideal sensors, the error measured after the settling.
struct TableA1Flight {
  double radius_m = 25.0, altitude_m = 20.0;  ///< the circle
  double wind_mps = 10.0, wind_from_deg = 270.0;
  double duration_s = 120.0, settle_s = 20.0;  ///< flown, and before the error counts
  unsigned seed = 42;
};

/// The reference speeds of the table's columns, m/s.
const std::vector<double>& TableA1SpeedsMps();
/// The attitude law's rates of the table's two sets of rows, Hz: every
/// physics step (400), and the seed's 30 (§5.1).
const std::vector<double>& TableA1AttitudeRatesHz();

/// One cell of the table.
struct TableA1Row {
  std::string controller;
  double attitude_rate_hz = 0.0;  ///< the attitude law's rate
  double speed_mps = 0.0;
  TrackingResult tracking;
  /// PE: the mean horizontal tracking error over the altitude, %.
  double pe_pct = 0.0;
};

/// `controller` on the circle at `speed_mps`, its attitude law at
/// `attitude_rate_hz` (the physics rate when it is that or 0); throws
/// fleetmap::Error (exit 4) when it diverges.
TableA1Row FlyTableA1(const mission::PlatformPhysics& physics, const std::string& controller,
                      double speed_mps, double attitude_rate_hz = 0.0);

/// At every attitude rate, every controller of ControllerNames() at every
/// speed, in that order.
std::vector<TableA1Row> TableA1(const mission::PlatformPhysics& physics);

}  // namespace fleetmap::control_sim
