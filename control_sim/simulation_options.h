#pragma once
#include <string>

namespace fleetmap::control_sim {

/// Mean wind plus turbulence (YAML section `simulation.wind`).
struct WindOptions {
  double speed_mps = 0.0;       ///< mean speed at 6 m (20 ft)
  double direction_deg = 0.0;   ///< where it blows from, clockwise from north
  bool turbulence = true;       ///< Dryden, MIL-F-8785C low altitude
  double gust_mps = 0.0;        ///< peak of discrete gusts
};

/// Options of the flight simulation (YAML section `simulation`).
struct SimulationOptions {
  std::string controller = "backstepping_fst";  ///< or "pid"
  double physics_rate_hz = 400.0;
  double control_rate_hz = 30.0;   ///< seed §5.1
  double imu_rate_hz = 100.0;
  double gps_rate_hz = 1.0;
  double gps_sigma_m = 1.5;        ///< horizontal GPS noise, 1 sigma
  double setup_time_s = 120.0;     ///< TL: preparing the vehicle on the ground
  WindOptions wind;

  bool IsValid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (controller != "pid" && controller != "backstepping_fst") {
      return fail("controller must be pid or backstepping_fst");
    }
    if (!(physics_rate_hz >= 400)) return fail("physics_rate_hz must be >= 400");
    if (!(control_rate_hz > 0 && control_rate_hz <= physics_rate_hz)) {
      return fail("control_rate_hz must be in (0, physics_rate_hz]");
    }
    if (!(wind.speed_mps >= 0)) return fail("wind speed_mps must be >= 0");
    return true;
  }
};

}  // namespace fleetmap::control_sim
