#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "control_sim/controller.h"
#include "control_sim/simulation_options.h"
#include "mission/flight_plan.h"
#include "mission/mission.h"

namespace fleetmap::control_sim {

/// A photo trigger: the true pose (for evaluation) and what the GPS and the
/// AHRS measured (what a real geotag holds).
struct CaptureEvent {
  std::string vehicle;
  int index = 0;      ///< photo number of this vehicle, from 0
  int waypoint = 0;   ///< index in the flight plan
  double t_s = 0.0;   ///< after the fleet's start
  mission::Utm true_utm{0, 0};
  double true_altitude_m = 0.0;           ///< above the take-off point
  Eigen::Vector3d true_rpy = Eigen::Vector3d::Zero();  ///< rad, ENU/FLU
  Eigen::Vector3d true_velocity = Eigen::Vector3d::Zero();
  mission::Utm measured_utm{0, 0};
  double measured_altitude_m = 0.0;
  Eigen::Vector3d measured_rpy = Eigen::Vector3d::Zero();
};

/// One row of the time series (log_rate_hz).
struct LogRow {
  double t_s;
  std::string phase;
  Eigen::Vector3d position;   ///< true, local ENU from the take-off site
  Eigen::Vector3d reference;
  double error_m;             ///< horizontal tracking error
  double speed_mps;
  Eigen::Vector3d rpy;        ///< rad
  Eigen::Vector3d wind;       ///< m/s
  double battery_pct;
  double power_w;
  int sortie = 1;             ///< which battery, from 1
};

/// What the seed measured (Tables III, IV, VII, VIII), per vehicle.
struct VehicleMetrics {
  double position_error_pct = 0.0;   ///< PE: mean horizontal error / altitude, against the truth
  /// PE as the seed could measure it, from the vehicle's own log: its
  /// estimated position against the reference (no GPS error in it).
  double position_error_estimate_pct = 0.0;
  double position_error_mean_m = 0.0;
  double position_error_rmse_m = 0.0;
  double position_error_max_m = 0.0;
  double altitude_error_pct = 0.0;   ///< HE: |mean h - h_ref| / h_ref (seed Table VII)
  double height_error_abs_mean_pct = 0.0;  ///< fleetmap's: mean |h - h_ref| / h_ref
  double altitude_error_rmse_m = 0.0;
  double altitude_error_max_m = 0.0;
  double altitude_error_max_at_s = 0.0;  ///< when it was largest
  double mean_altitude_m = 0.0;
  double mean_speed_mps = 0.0;       ///< V during legs
  double wind_mean_mps = 0.0;        ///< VW
  double wind_max_mps = 0.0;
  double effective_time_s = 0.0;     ///< TE: moving between waypoints
  double hover_time_s = 0.0;         ///< T̄E: hovering at waypoints
  double coverage_time_s = 0.0;      ///< TC = TE + T̄E (seed Table VIII)
  double airborne_time_s = 0.0;      ///< fleetmap's: in the air, climbs and descents too
  double setup_time_s = 0.0;         ///< simulation.setup_time_s
  double grounded_time_s = 0.0;      ///< TL: setup, then on the ground (start delay, swaps)
  double mission_time_s = 0.0;       ///< TM = TL + TC
  /// fleetmap's: from the setup's start to the last touchdown.
  double elapsed_time_s = 0.0;
  double path_length_m = 0.0;        ///< P, flown
  double battery_used_pct = 0.0;
  double energy_wh = 0.0;            ///< drawn from every pack
  std::vector<double> sortie_energy_wh;  ///< drawn from each pack, in order
  int photos = 0;
  int photos_planned = 0;
  bool returned_home = false;        ///< the reserve was reached first
  bool aborted = false;              ///< simulation.abort_at_s sent it home
  bool critical_battery = false;     ///< the battery reached its critical level in the air
  bool forced_landing = false;       ///< and the vehicle came down where it was
  int sorties = 0;                   ///< take-offs (batteries used)
};

/// One vehicle's simulated flight.
struct FlightLog {
  std::string vehicle;
  std::string controller;
  mission::Utm origin{0, 0};   ///< UTM of the local frame's origin
  std::vector<LogRow> rows;
  std::vector<CaptureEvent> captures;
  VehicleMetrics metrics;
  std::vector<std::string> warnings;
  /// What no operator may let happen (the battery reached its critical
  /// level in the air).
  std::vector<std::string> errors;
};

/// The fleet's flights.
struct FleetFlight {
  std::vector<FlightLog> vehicles;
  /// Closest approach of two airborne vehicles; infinity when no two were
  /// in the air together (a fleet of one).
  double min_separation_m = std::numeric_limits<double>::infinity();
  std::string min_separation_where;
  /// Closest horizontal approach of an airborne vehicle to a no-fly zone, m
  /// (0: one flew into it; infinity when the field has none).
  double no_fly_clearance_m = 0.0;
  std::string no_fly_clearance_where;
  /// Every time two airborne vehicles came closer than min_separation_m.
  std::vector<std::string> separation_breaches;
  std::vector<std::string> warnings;
  std::vector<std::string> errors;
};

/// The corners of a way from `from` to `to` that keeps clear of the no-fly
/// zones (empty: the straight line is clear); the planner's detour, so that
/// returns and resumptions fly as the planned legs do.
using RouteFn =
    std::function<std::vector<mission::Utm>(const mission::Utm& from, const mission::Utm& to)>;

/// Flies one plan: take-off, legs on a trapezoidal-speed reference, hover
/// and capture at each photo waypoint, landing. A landing followed by a
/// take-off in the plan ends a sortie: the battery is swapped on the
/// ground (battery_swap_s) while the vehicle has packs left. At the
/// reserve, or at its abort time, the vehicle flies home along `route`;
/// after a reserve return it resumes where it stopped on a fresh pack, if
/// it has one. A battery at its critical level in the air (with the
/// descent's energy above it) is a forced landing where the vehicle is (an
/// error). Throws fleetmap::Error (exit 4) when the
/// controller diverges.
FlightLog FlyPlan(const mission::FlightPlan& plan, const mission::Vehicle& vehicle,
                  const SimulationOptions& options, double reserve_fraction,
                  unsigned seed, const RouteFn& route = {});

/// Flies every plan on a common clock (each with its own wind and sensor
/// noise streams, from the seed) and measures the fleet's separation (a
/// warning for each pair that came closer than `min_separation_m`) and how
/// close the flights came to the field's no-fly zones (a warning for each
/// vehicle that flew into one).
FleetFlight FlyFleet(const mission::Mission& mission,
                     const std::vector<mission::FlightPlan>& plans,
                     const SimulationOptions& options, double reserve_fraction,
                     const RouteFn& route = {}, double min_separation_m = 0.0);

/// Tracking of an arbitrary reference (for the seed's Table A.1): starts at
/// rest at ref(0), flies for `duration_s`, measures from `settle_s` on.
struct TrackingResult {
  double mean_error_m = 0.0;
  double rmse_m = 0.0;
  double max_error_m = 0.0;
  double mean_speed_mps = 0.0;
  double mean_altitude_m = 0.0;
  double altitude_error_pct = 0.0;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
};
TrackingResult FlyReference(const mission::PlatformPhysics& physics,
                            const SimulationOptions& options, const ReferenceFn& ref,
                            double duration_s, double settle_s, unsigned seed);

}  // namespace fleetmap::control_sim
