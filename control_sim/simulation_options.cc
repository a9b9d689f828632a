#include "control_sim/simulation_options.h"

namespace fleetmap::control_sim {
namespace {

OptionSchema<WindOptions> WindSchema() {
  using O = WindOptions;
  return OptionSchema<O>()
      .Number("speed_mps", &O::speed_mps, {0, 60}, "mean wind at 6 m (20 ft), m/s")
      .Number("direction_deg", &O::direction_deg, {-360, 360},
              "direction it blows from, clockwise from north, degrees")
      .Bool("turbulence", &O::turbulence, "Dryden turbulence (MIL-F-8785C)")
      .Number("gust_mps", &O::gust_mps, {0, 60}, "peak of discrete 1-cosine gusts, m/s")
      .Number("gust_period_s", &O::gust_period_s, {1, 1e5}, "mean time between gusts, s")
      .Number("slope_stream_mps", &O::slope_stream_mps, {-20, 20},
              "peak vertical slope stream, m/s")
      .Number("slope_length_m", &O::slope_length_m, {1, 1e5}, "its wavelength over the field, m");
}

OptionSchema<SensorOptions> SensorSchema() {
  using O = SensorOptions;
  return OptionSchema<O>()
      .Number("gps_sigma_m", &O::gps_sigma_m, {0, 100}, "GPS horizontal error, 1 σ, m")
      .Number("gps_vertical_sigma_m", &O::gps_vertical_sigma_m, {0, 100},
              "GPS vertical error, 1 σ, m")
      .Number("gps_correlation_s", &O::gps_correlation_s, {0, 1e5, true},
              "correlation time of the GPS error (a Gauss-Markov process), s")
      .Number("baro_sigma_m", &O::baro_sigma_m, {0, 100}, "barometer noise, m")
      .Number("attitude_sigma_deg", &O::attitude_sigma_deg, {0, 30},
              "AHRS attitude noise, degrees")
      .Number("gyro_sigma_dps", &O::gyro_sigma_dps, {0, 100}, "gyro noise, degrees/s")
      .Number("accel_sigma_mps2", &O::accel_sigma_mps2, {0, 10}, "accelerometer noise, m/s²")
      .Bool("ideal", &O::ideal, "the controller sees the true state");
}

OptionSchema<GainOptions> GainSchema() {
  using O = GainOptions;
  return OptionSchema<O>()
      .Number("position_hz", &O::position_hz, {0, 1000, true}, "position loop bandwidth, Hz")
      .Number("attitude_hz", &O::attitude_hz, {0, 10000, true},
              "attitude loop bandwidth, Hz (rate loop 3x)")
      .Number("integral", &O::integral, {0, 100}, "integral action, fraction of the bandwidth");
}

}  // namespace

const OptionSchema<SimulationOptions>& SimulationOptions::Schema() {
  using O = SimulationOptions;
  static const OptionSchema<O> schema = OptionSchema<O>()
        .Choice("controller", &O::controller, ControllerNames(),
                 "flight controller (the four rows of Table A.1's ablation, "
                 "[simulation](simulation.md))")
        .Number("physics_rate_hz", &O::physics_rate_hz, {400, 100000},
                "RK4 integration rate, Hz")
        .Number("control_rate_hz", &O::control_rate_hz, {0, 10000, true},
                "outer control loop (paper §5.1), Hz; at most `physics_rate_hz`")
        .Number("attitude_rate_hz", &O::attitude_rate_hz, {0, 100000},
                "attitude law's update rate, Hz (the seed's is 30); 0: every physics step; the "
                "rate damping runs every physics step ([simulation](simulation.md)); at most "
                "`physics_rate_hz`")
        .Number("imu_rate_hz", &O::imu_rate_hz, {0, 10000, true},
                "IMU rate, Hz; at most `physics_rate_hz`")
        .Number("gps_rate_hz", &O::gps_rate_hz, {0, 100, true}, "GPS rate, Hz; at most `imu_rate_hz`")
        .Number("baro_rate_hz", &O::baro_rate_hz, {0, 1000, true}, "barometer rate, Hz")
        .Number("log_rate_hz", &O::log_rate_hz, {1, 1000}, "rows of `flight/<vehicle>.csv`, Hz")
        .Number("setup_time_s", &O::setup_time_s, Range::NonNegative(),
                "TL, ground preparation time, s")
        .Number("max_accel_mps2", &O::max_accel_mps2, {0, 20, true},
                "acceleration of the reference trajectory, m/s²")
        .Number("waypoint_radius_m", &O::waypoint_radius_m, {0, 100, true},
                "photo taken once the estimate is this close, m")
        .Number("settle_speed_mps", &O::settle_speed_mps, {0, 10, true}, "and this slow, m/s")
        .Number("max_time_s", &O::max_time_s, {1, 1e6}, "safety stop of the simulation, s")
        .Number("battery_swap_s", &O::battery_swap_s, {0, 86400},
                "time on the ground between two sorties, s")
        .Number("critical_battery_pct", &O::critical_battery_pct, {0, 50},
                "charge at which a vehicle lands where it is (PX4's emergency level), %; the "
                "descent's energy is budgeted above it, and reaching it is an error (exit 5)")
        .Nested("wind", &O::wind, WindSchema())
        .Nested("sensors", &O::sensors, SensorSchema())
        .Nested("gains", &O::gains, GainSchema());
  return schema;
}

bool SimulationOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!Schema().Check(*this, why)) return false;
  if (control_rate_hz > physics_rate_hz) {
    return fail("control_rate_hz must be in (0, physics_rate_hz]");
  }
  if (attitude_rate_hz > physics_rate_hz) {
    return fail("attitude_rate_hz must be in [0, physics_rate_hz] (0: the physics rate)");
  }
  if (imu_rate_hz > physics_rate_hz) return fail("imu_rate_hz must be in (0, physics_rate_hz]");
  if (gps_rate_hz > imu_rate_hz) return fail("gps_rate_hz must be in (0, imu_rate_hz]");
  return true;
}

}  // namespace fleetmap::control_sim
