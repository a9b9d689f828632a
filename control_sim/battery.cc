#include "control_sim/battery.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/constants.h"

namespace fleetmap::control_sim {

double PowerW(const mission::PlatformPhysics& p, double thrust_n, double airspeed_mps,
              double climb_mps) {
  constexpr double kRho = 1.225;
  const double area = 4.0 * std::numbers::pi * p.rotor_radius_m * p.rotor_radius_m;
  const double vh2 = std::max(thrust_n, 0.0) / (2.0 * kRho * area);
  double vi = std::sqrt(vh2);
  for (int i = 0; i < 20; ++i) {
    vi = vh2 / std::sqrt(airspeed_mps * airspeed_mps + vi * vi);
  }
  const double induced = thrust_n * vi;
  const double climb = thrust_n * std::max(0.0, climb_mps);
  const double parasitic = p.drag_coeff_nspm * airspeed_mps * airspeed_mps;
  return (induced + climb + parasitic) / p.power_efficiency + p.avionics_w;
}

double HoverEnduranceMin(const mission::PlatformPhysics& p) {
  return p.battery_wh * 60.0 / PowerW(p, p.mass_kg * kGravityMps2, 0.0, 0.0);
}

double EfficiencyForHoverMin(const mission::PlatformPhysics& p, double minutes) {
  mission::PlatformPhysics ideal = p;
  ideal.power_efficiency = 1.0;
  ideal.avionics_w = 0.0;
  const double induced_w = PowerW(ideal, p.mass_kg * kGravityMps2, 0.0, 0.0);
  const double budget_w = p.battery_wh * 60.0 / minutes - p.avionics_w;
  if (!(budget_w > 0) || induced_w > budget_w) return 0.0;
  return induced_w / budget_w;
}

}  // namespace fleetmap::control_sim
