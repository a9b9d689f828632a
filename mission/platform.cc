#include "mission/platform.h"

#include <cmath>

#include "core/constants.h"

namespace fleetmap::mission {
namespace {

// A row of the seed's Table V (top speed 50 km/h for both).
Platform TableV(const std::string& name, double diameter_m, double mass_kg, double payload_kg,
                double autonomy_min, double wind_load_mps) {
  Platform p;
  p.name = name;
  p.diameter_m = diameter_m;
  p.mass_kg = mass_kg;
  p.payload_kg = payload_kg;
  p.autonomy_min = autonomy_min;
  p.wind_load_mps = wind_load_mps;
  p.max_speed_mps = 50.0 / 3.6;
  return p;
}

}  // namespace

std::map<std::string, Platform> BuiltinPlatforms() {
  std::map<std::string, Platform> p;

  // Seed Table V; physics from AscTec's public Hummingbird data (as used by
  // RotorS): mass with battery 0.68 kg, inertia, arm, k_f, moment constant,
  // rotor limit and motor time constants. Battery: 3S 2100 mAh LiPo.
  Platform hb = TableV("hummingbird", 0.63, 0.6, 0.2, 25.0, 8.0);
  // Calibrated so that hover on the full battery lasts Table V's 25 min
  // (control_sim::EfficiencyForHoverMin; 0.70 gave 28.3 min).
  hb.physics.power_efficiency = 0.6098;
  p[hb.name] = hb;

  // Seed Table V; physics scaled from the Hummingbird: arm by diameter,
  // inertia by m r^2, rotor constant so that hover needs ~60 % of the rotor
  // limit, 12 in propellers (assumed), battery sized for the 20 min of
  // Table V (assumed, not published).
  Platform ar = TableV("ar100", 1.0, 1.32, 0.25, 20.0, 8.0);
  const double scale_r = 1.0 / 0.63;
  const double scale_m = 1.32 / 0.68;
  ar.physics.mass_kg = 1.32;
  ar.physics.arm_m = 0.17 * scale_r;
  ar.physics.inertia_kgm2 =
      PlatformPhysics{}.inertia_kgm2 * scale_m * scale_r * scale_r;
  ar.physics.max_rotor_speed_radps = 600.0;
  ar.physics.thrust_coeff = 1.32 * kGravityMps2 / 4.0 / std::pow(0.6 * 600.0, 2);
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
  if (max_thrust_n <= physics.mass_kg * kGravityMps2) {
    return "rotors cannot lift the vehicle (max thrust " +
           std::to_string(max_thrust_n) + " N <= weight)";
  }
  return "";
}

}  // namespace fleetmap::mission
