#pragma once
#include <Eigen/Core>
#include <map>
#include <string>

namespace fleetmap::mission {

/// Physical parameters the flight simulator needs (SI units).
struct PlatformPhysics {
  double mass_kg = 0.68;
  Eigen::Vector3d inertia_kgm2{0.007, 0.007, 0.012};  ///< body diagonal
  double arm_m = 0.17;                 ///< rotor hub to centre
  double thrust_coeff = 8.54858e-6;    ///< k_f, N/(rad/s)^2
  double moment_coeff = 0.016;         ///< yaw torque / thrust, m
  double max_rotor_speed_radps = 838.0;
  double motor_time_up_s = 0.0125;
  double motor_time_down_s = 0.025;
  double drag_coeff_nspm = 0.10;       ///< linear body drag, N/(m/s)
  double rotor_radius_m = 0.10;        ///< propeller radius (8 in props)
  double battery_wh = 23.3;            ///< usable energy
  double power_efficiency = 0.70;      ///< motor x ESC x figure of merit
  double avionics_w = 5.0;             ///< autopilot, radio, camera
};

/// A vehicle type: the seed's Table V figures plus simulation physics.
struct Platform {
  std::string name;
  double diameter_m = 0.0;
  double mass_kg = 0.0;        ///< Table V weight
  double payload_kg = 0.0;
  double autonomy_min = 0.0;   ///< flight endurance
  double wind_load_mps = 0.0;  ///< strongest wind it flies in
  double max_speed_mps = 0.0;
  PlatformPhysics physics;

  /// Why the platform is unusable ("" when fine).
  std::string Problem() const;
};

/// The platforms fleetmap knows without configuration: "ar100" and
/// "hummingbird" (seed Table V).
std::map<std::string, Platform> BuiltinPlatforms();

}  // namespace fleetmap::mission
