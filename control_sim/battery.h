#pragma once
#include <algorithm>

#include "mission/platform.h"

namespace fleetmap::control_sim {

/// Electrical power a multirotor draws (W) for total thrust `thrust_n`,
/// airspeed `airspeed_mps` and climb rate: momentum theory induced power
/// (v_i = v_h^2 / sqrt(V^2 + v_i^2), v_h = sqrt(T / (2 rho A)), A the four
/// rotor disks), climb power T max(0, v_z), parasitic drag power c V^2,
/// all divided by power_efficiency, plus avionics.
double PowerW(const mission::PlatformPhysics& p, double thrust_n, double airspeed_mps,
              double climb_mps);

/// Minutes the platform hovers on a full battery, at its weight.
double HoverEnduranceMin(const mission::PlatformPhysics& p);

/// The power_efficiency (motor x ESC x figure of merit) with which hovering
/// on a full battery lasts `minutes`: how a platform's published endurance
/// (Table V's autonomy) calibrates the energy model. 0 when no efficiency
/// up to 1 reaches it.
double EfficiencyForHoverMin(const mission::PlatformPhysics& p, double minutes);

/// Energy bookkeeping of one battery.
class Battery {
 public:
  explicit Battery(double capacity_wh) : capacity_j_(capacity_wh * 3600.0) {}
  void Drain(double power_w, double dt) { used_j_ += power_w * dt; }
  /// Remaining fraction, 0..1.
  double Remaining() const { return std::max(0.0, 1.0 - used_j_ / capacity_j_); }
  double UsedWh() const { return used_j_ / 3600.0; }
  double RemainingWh() const { return std::max(0.0, capacity_j_ - used_j_) / 3600.0; }

 private:
  double capacity_j_;
  double used_j_ = 0.0;
};

}  // namespace fleetmap::control_sim
