#include "control_sim/table_a1.h"

#include "control_sim/trajectories.h"

namespace fleetmap::control_sim {

const std::vector<double>& TableA1SpeedsMps() {
  static const std::vector<double> speeds = {2.0, 5.0, 10.0};
  return speeds;
}

const std::vector<double>& TableA1AttitudeRatesHz() {
  static const std::vector<double> rates = {SimulationOptions().physics_rate_hz, 30.0};
  return rates;
}

TableA1Row FlyTableA1(const mission::PlatformPhysics& physics, const std::string& controller,
                      double speed_mps, double attitude_rate_hz) {
  const TableA1Flight f;
  SimulationOptions o;
  o.attitude_rate_hz = attitude_rate_hz >= o.physics_rate_hz ? 0.0 : attitude_rate_hz;
  o.wind.speed_mps = f.wind_mps;
  o.wind.direction_deg = f.wind_from_deg;
  o.sensors.ideal = true;
  o.controller = controller;
  TableA1Row row;
  row.controller = controller;
  row.attitude_rate_hz = o.attitude_rate_hz > 0 ? o.attitude_rate_hz : o.physics_rate_hz;
  row.speed_mps = speed_mps;
  row.tracking =
      FlyReference(physics, o, CircleReference(f.radius_m, f.altitude_m, speed_mps), f.duration_s,
                   f.settle_s, f.seed);
  row.pe_pct = 100 * row.tracking.mean_error_m / f.altitude_m;
  return row;
}

std::vector<TableA1Row> TableA1(const mission::PlatformPhysics& physics) {
  std::vector<TableA1Row> rows;
  for (double hz : TableA1AttitudeRatesHz()) {
    for (const std::string& c : ControllerNames()) {
      for (double v : TableA1SpeedsMps()) rows.push_back(FlyTableA1(physics, c, v, hz));
    }
  }
  return rows;
}

}  // namespace fleetmap::control_sim
