#pragma once
#include <map>
#include <string>
#include <vector>

#include "core/option_schema.h"

namespace fleetmap::control_sim {

/// The controllers of Table A.1's ablation: "pid" (cascade PID, the
/// commercial baseline: no trajectory feed-forward), "pid_ff" (the same
/// with the reference's acceleration fed forward, as the backstepping
/// controllers have), "backstepping" (seed eqs. 7-12, without eq. 13's
/// set-point rates) and "backstepping_fst" (seed eqs. 7-13).
inline const std::vector<std::string>& ControllerNames() {
  static const std::vector<std::string> names = {"pid", "pid_ff", "backstepping",
                                                 "backstepping_fst"};
  return names;
}

/// Mean wind plus turbulence (YAML section `simulation.wind`).
struct WindOptions {
  double speed_mps = 0.0;       ///< mean speed at 6 m (20 ft)
  double direction_deg = 0.0;   ///< where it blows from, clockwise from north
  bool turbulence = true;       ///< Dryden, MIL-F-8785C low altitude
  double gust_mps = 0.0;        ///< peak of 1-cosine discrete gusts
  double gust_period_s = 60.0;  ///< mean time between gusts
  double slope_stream_mps = 0.0;  ///< peak vertical stream over the slopes
  double slope_length_m = 150.0;  ///< wavelength of the slope stream
};

/// Sensor noise (YAML section `simulation.sensors`).
struct SensorOptions {
  double gps_sigma_m = 1.5;        ///< horizontal GPS error, 1 sigma
  double gps_vertical_sigma_m = 3.0;
  double gps_correlation_s = 60.0; ///< GPS error is a Gauss-Markov process
  double baro_sigma_m = 0.3;       ///< barometric altitude noise
  double attitude_sigma_deg = 0.5; ///< AHRS attitude noise
  double gyro_sigma_dps = 0.2;     ///< rate gyro noise
  double accel_sigma_mps2 = 0.05;  ///< accelerometer noise
  bool ideal = false;              ///< the controller sees the true state
};

/// Controller gains (YAML section `simulation.gains`), as loop bandwidths
/// in Hz; both controllers use them for the same loops (the rate loop is
/// three times the attitude loop).
struct GainOptions {
  double position_hz = 0.5;   ///< outer (position) loop
  /// Inner (attitude) loop. 2 Hz was at the edge of what the motors' lag
  /// and the 100 Hz AHRS allow: with sensor noise the attitude fell into
  /// 30-degree oscillations that pumped the thrust (climbs of up to 49 m
  /// on the shipped fields); 3 Hz diverges. 1.5 Hz keeps a margin.
  double attitude_hz = 1.5;
  double integral = 0.15;     ///< integral action, fraction of the bandwidth
};

/// Options of the flight simulation (YAML section `simulation`).
struct SimulationOptions {
  std::string controller = "backstepping_fst";  ///< one of ControllerNames()
  double physics_rate_hz = 400.0;
  double control_rate_hz = 30.0;   ///< outer (position) loop, seed §5.1
  /// The attitude law's update rate (the seed's 30 samples per second on
  /// the HL processor, §5.1), for every controller alike; the rate damping
  /// runs every physics step. 0: every physics step.
  double attitude_rate_hz = 0.0;
  double imu_rate_hz = 100.0;
  double gps_rate_hz = 1.0;
  double baro_rate_hz = 20.0;
  double log_rate_hz = 10.0;       ///< rows of OUT/flight/<vehicle>.csv
  double setup_time_s = 120.0;     ///< TL: preparing the vehicle on the ground
  double max_accel_mps2 = 2.0;     ///< reference trajectory acceleration
  double waypoint_radius_m = 1.0;  ///< how close before a photo is taken
  double settle_speed_mps = 0.5;   ///< and how slow
  double max_time_s = 7200.0;      ///< safety stop of the simulation
  double battery_swap_s = 120.0;   ///< on the ground between two sorties
  /// The charge at which a vehicle lands where it is, %: PX4's emergency
  /// level (BAT_EMERGEN_THR, 5 %). The descent's energy is budgeted above it.
  double critical_battery_pct = 5.0;
  /// Vehicle id -> time after the fleet's start at which the operator
  /// aborts its flight and it returns home.
  std::map<std::string, double> abort_at_s;
  WindOptions wind;
  SensorOptions sensors;
  GainOptions gains;

  /// The options' table: keys (wind.*, sensors.*, gains.* in their own
  /// mappings), ranges, defaults, meanings; abort_at_s is read apart.
  static const OptionSchema<SimulationOptions>& Schema();
  /// Every option in its range (Schema), the rates in order; the reason in
  /// `*why` otherwise.
  bool IsValid(std::string* why) const;
};

}  // namespace fleetmap::control_sim
