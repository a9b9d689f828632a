#pragma once
#include <string>
#include <vector>

#include "mission/flight_plan.h"
#include "mission/mission.h"
#include "planning/coverage.h"
#include "planning/grid.h"
#include "planning/grid_options.h"
#include "planning/negotiation.h"

namespace fleetmap::planning {

/// One vehicle's coverage plan.
struct VehiclePlan {
  std::string id;
  double altitude_m = 0.0;        ///< flown (altitude layers may raise it)
  std::vector<CellPath> parts;    ///< one per connected part of its sub-area
  std::vector<std::string> reasons;  ///< why each part's planner won
  mission::FlightPlan flight;
  int cells = 0;          ///< photo cells
  int turns = 0;
  int revisits = 0;
  int detour_waypoints = 0;      ///< plain waypoints leading around no-fly zones
  double path_length_m = 0.0;    ///< whole flight, take-off to landing
  std::string planner;           ///< wavefront, sweep or mixed
  bool search_complete = false;          ///< every part's min-turn search finished
  double planning_time_s = 0.0;
  double flight_time_s = 0.0;    ///< estimate
  double endurance_s = 0.0;      ///< autonomy less the reserve
};

/// The whole fleet's coverage (seed §3).
struct SurveyPlan {
  Grid grid;
  std::vector<VehiclePlan> vehicles;  ///< participants, fleet order
  int target_cells = 0;
  int sampled_cells = 0;
  int security_cells = 0;
  int no_fly_cells = 0;
  double qos = 0.0;               ///< sampled / target (seed eq. 14)
  int total_turns = 0;
  double planning_time_s = 0.0;
  double min_separation_m = 0.0;  ///< closest planned approach of two vehicles
  std::vector<std::string> warnings;
};

/// Samples the negotiated sub-areas and plans a coverage path and a flight
/// plan for every participating vehicle. Throws fleetmap::Error for a grid
/// beyond grid.max_cells.
/// The altitudes of grid.separation: altitude, m: each vehicle at its own
/// altitude_m, raised where needed to stand `step_m` above the layer below
/// (vehicles taken from the lowest asked altitude up; ties keep fleet
/// order). `order` receives the fleet indices from the lowest layer up.
std::vector<double> LayerAltitudesM(const std::vector<double>& asked_m, double step_m,
                                    std::vector<int>* order);

SurveyPlan PlanSurvey(const mission::Mission& mission,
                      const NegotiationResult& negotiation,
                      const GridOptions& grid, const CoverageOptions& coverage,
                      double reserve_fraction);

/// Position of a flight plan at time t, flown at its speed (vertical legs at
/// 2 m/s, holds at photo waypoints); UTM x, y and altitude.
Eigen::Vector3d PlannedPosition(const mission::FlightPlan& plan, double t_s);
/// Planned arrival time at each waypoint after the fleet's start (start
/// delay included, holds excluded), s.
std::vector<double> WaypointTimesS(const mission::FlightPlan& plan);
/// Planned duration of a flight plan from its own take-off, s.
double PlannedDurationS(const mission::FlightPlan& plan);

}  // namespace fleetmap::planning
