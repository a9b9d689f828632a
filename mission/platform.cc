#include "mission/platform.h"

#include <cmath>

namespace fleetmap::mission {

std::map<std::string, Platform> BuiltinPlatforms() {
  std::map<std::string, Platform> p;

  // Seed Table V; physics from AscTec's public Hummingbird data (as used by
  // RotorS): mass with battery 0.68 kg, inertia, arm, k_f, moment constant,
  // rotor limit and motor time constants. Battery: 3S 2100 mAh LiPo.
  Platform hb;
  hb.name = "hummingbird";
  hb.diameter_m = 0.63;
  hb.mass_kg = 0.6;
  hb.payload_kg = 0.2;
  hb.autonomy_min = 25.0;
  hb.wind_load_mps = 8.0;
  hb.max_speed_mps = 50.0 / 3.6;
  hb.physics = PlatformPhysics{};
  // Calibrated so that hover on the full battery lasts Table V's 25 min
  // (control_sim::EfficiencyForHoverMin; 0.70 gave 28.3 min).
  hb.physics.power_efficiency = 0.6098;
  p[hb.name] = hb;

  // Seed Table V; physics scaled from the Hummingbird: arm by diameter,
  // inertia by m r^2, rotor constant so that hover needs ~60 % of the rotor
  // limit, 12 in propellers (assumed), battery sized for the 20 min of
  // Table V (assumed, not published).
  Platform ar;
  ar.name = "ar100";
  ar.diameter_m = 1.0;
  ar.mass_kg = 1.32;
  ar.payload_kg = 0.25;
  ar.autonomy_min = 20.0;
  ar.wind_load_mps = 8.0;
  ar.max_speed_mps = 50.0 / 3.6;
  const double scale_r = 1.0 / 0.63;
  const double scale_m = 1.32 / 0.68;
  ar.physics.mass_kg = 1.32;
  ar.physics.arm_m = 0.17 * scale_r;
  ar.physics.inertia_kgm2 =
      PlatformPhysics{}.inertia_kgm2 * scale_m * scale_r * scale_r;
  ar.physics.max_rotor_speed_radps = 600.0;
  ar.physics.thrust_coeff = 1.32 * 9.81 / 4.0 / std::pow(0.6 * 600.0, 2);
  ar.physics.drag_coeff_nspm = 0.20;
  ar.physics.rotor_radius_m = 0.15;
  // Sized so that hover power (momentum theory) lasts the 20 min of Table V.
  ar.physics.battery_wh = 30.0;
  ar.physics.power_efficiency = 0.6587;  // hover lasts Table V's 20 min
  p[ar.name] = ar;
  return p;
}

std::string Platform::Problem() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(autonomy_min)) return "autonomy_min must be > 0";
  if (!positive(max_speed_mps)) return "max_speed_mps must be > 0";
  if (!positive(physics.mass_kg)) return "physics mass_kg must be > 0";
  if (!positive(physics.battery_wh)) return "battery_wh must be > 0";
  const double max_thrust_n = 4.0 * physics.thrust_coeff *
                              physics.max_rotor_speed_radps *
                              physics.max_rotor_speed_radps;
  if (max_thrust_n <= physics.mass_kg * 9.81) {
    return "rotors cannot lift the vehicle (max thrust " +
           std::to_string(max_thrust_n) + " N <= weight)";
  }
  return "";
}

}  // namespace fleetmap::mission
