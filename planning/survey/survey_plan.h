#pragma once
#include <limits>
#include <string>
#include <vector>

#include "mission/flight_plan.h"
#include "mission/mission.h"
#include "planning/coverage/coverage.h"
#include "planning/coverage/grid.h"
#include "planning/coverage/grid_options.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/plan_timing.h"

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
  /// The boustrophedon's turns on the same parts and grid: the baseline
  /// the report compares with when there are no paper figures.
  int boustrophedon_turns = 0;
  int detour_waypoints = 0;      ///< plain waypoints leading around no-fly zones
  double path_length_m = 0.0;    ///< whole flight, take-off to landing
  std::string planner;           ///< the planners that won its parts, joined by +
  bool search_complete = false;          ///< every part's min-turn search finished
  double planning_time_s = 0.0;
  /// Estimated flight time of all sorties (take-off to touchdown, as
  /// flown from rest to rest at each waypoint), swaps excluded, s.
  double flight_time_s = 0.0;
  double endurance_s = 0.0;      ///< one pack's autonomy less the reserve
  int batteries = 1;             ///< packs it has
  int sorties = 1;               ///< packs the plan uses
  std::vector<double> sortie_time_s;  ///< each sortie's estimate
  int photos_dropped = 0;        ///< cells beyond its packs (allow_partial)
  double time_short_s = 0.0;     ///< flight time those still needed
  /// The least flight time any plan of its photos could take (LowerBoundS), s.
  double lower_bound_s = 0.0;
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
  int total_boustrophedon_turns = 0;
  double planning_time_s = 0.0;
  /// Closest planned approach of two vehicles; infinity for a fleet of one.
  double min_separation_m = std::numeric_limits<double>::infinity();
  /// The same after the navigation margins (GridOptions), the figure that
  /// must reach grid.min_separation_m.
  double min_separation_with_margin_m = std::numeric_limits<double>::infinity();
  std::vector<std::string> warnings;
};

/// What the packs and the simulated flight allow the plans.
struct SurveyLimits {
  double reserve_fraction = 0.2;  ///< of each pack, kept for the return
  double battery_swap_s = 120.0;  ///< simulation.battery_swap_s
  double accel_mps2 = 2.0;        ///< simulation.max_accel_mps2
  /// Cells beyond a vehicle's packs are dropped (QoS falls) instead of
  /// failing the plan.
  bool allow_partial = false;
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
/// The height between two altitude layers: grid.layer_spacing_m, or the
/// separation plus the vertical margin when that is more, m.
double LayerStepM(const GridOptions& options);

/// Each vehicle's flight is cut into sorties that keep the reserve
/// (SplitIntoSorties); a plan that needs more packs than a vehicle has
/// keeps what they allow and records the rest (photos_dropped).
SurveyPlan PlanSurvey(const mission::Mission& mission,
                      const NegotiationResult& negotiation,
                      const GridOptions& grid, const CoverageOptions& coverage,
                      const SurveyLimits& limits);
/// The grid PlanSurvey would build for the whole fleet, checked before the
/// negotiation (a grid beyond grid.max_cells is an error).
void CheckSurveyGrid(const mission::Mission& mission, const GridOptions& grid);

/// With the default limits and this reserve.
SurveyPlan PlanSurvey(const mission::Mission& mission,
                      const NegotiationResult& negotiation,
                      const GridOptions& grid, const CoverageOptions& coverage,
                      double reserve_fraction);

/// The plan that photographs `cells` (target cells of `flown.grid`) again:
/// each by the vehicle whose share holds it, at its altitude, along the
/// coverage planner's path, cut into sorties by its packs, take-offs
/// delayed to keep the vehicles apart. Vehicles with nothing to fly are
/// left out.
SurveyPlan PlanReflight(const mission::Mission& mission, const SurveyPlan& flown,
                        const std::vector<int>& cells, const GridOptions& options,
                        const CoverageOptions& coverage, const SurveyLimits& limits);

/// When the fleet is done: the last landing, start delays included, s.
double FleetDoneS(const SurveyPlan& survey);

}  // namespace fleetmap::planning
