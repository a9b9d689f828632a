#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/option_schema.h"
#include "planning/coverage/grid.h"

namespace fleetmap::planning {

/// Which coverage planners run: kAuto the decomposition, and the
/// wavefront's exact search on parts of at most kExactSearchCells; or one.
enum class PlannerChoice { kAuto, kDecomposition, kWavefront, kSweep };
inline const std::vector<std::string>& PlannerChoiceNames() {
  static const std::vector<std::string> names = {"auto", "decomposition", "wavefront", "sweep"};
  return names;
}

/// What the planners minimise: the flight time, or the fewest turns (then
/// the soonest done; each turn costs kTurnWeightS more).
enum class CoverageObjective { kFlightTime, kTurns };
inline const std::vector<std::string>& CoverageObjectiveNames() {
  static const std::vector<std::string> names = {"flight_time", "turns"};
  return names;
}

/// Options of the coverage planners (YAML section `coverage`); the ranges
/// and meanings are in Schema().
struct CoverageOptions {
  PlannerChoice planner = PlannerChoice::kAuto;
  CoverageObjective objective = CoverageObjective::kFlightTime;
  long node_budget = 2'000'000;  ///< min-turn search nodes per sub-area
  double turn_time_s = 3.0;      ///< stop, yaw and accelerate at a turn
  double photo_hold_s = 1.0;     ///< hover at a photo waypoint

  /// The options' table: keys, ranges, defaults, meanings.
  static const OptionSchema<CoverageOptions>& Schema();
  /// Every option in its range (Schema); the reason in `*why` otherwise.
  bool IsValid(std::string* why) const;
};

/// A sub-area to cover: 4-connected cells of one grid.
struct CoverageProblem {
  const Grid* grid = nullptr;
  std::vector<int> cells;      ///< grid indices, connected
  mission::Utm entry{0, 0};    ///< where the vehicle comes from
  mission::Utm exit{0, 0};     ///< where it goes next (goal)
  double speed_mps = 5.0;
};

/// A path through the cells: consecutive cells are 4-neighbours; the first
/// visit of each cell takes its photo, later visits are revisits.
struct CellPath {
  std::string planner;
  std::string detail;  ///< how the planner made it
  std::vector<int> cells;
  int turns = 0;
  int revisits = 0;
  /// The min-turn search finished within its budget: the path is the
  /// fewest-turn revisit-free one, or (revisits > 0) none exists.
  bool search_complete = false;
  long nodes = 0;         ///< search nodes expanded
  double length_m = 0.0;  ///< through the cell centres
  double time_s = 0.0;    ///< estimate: length / speed + turns + photos
};

/// One coverage strategy (a strategy chosen by name, docs/architecture.md).
class CoveragePlanner {
 public:
  virtual ~CoveragePlanner() = default;
  virtual std::string name() const = 0;
  virtual CellPath Plan(const CoverageProblem& problem,
                        const CoverageOptions& options) const = 0;
};

/// Seed §3.3: wavefront (BFS distance transform from the goal cell), then a
/// depth-limited search from every start cell (nearest the entry first,
/// each bounded by the best before it) that tracks the gradient and
/// backtracks over the choices, keeping the revisit-free path of fewest
/// turns (ties: the one ending nearest the goal, then the start nearest the
/// entry). Branch and bound with dead-end pruning; exact when it finishes
/// within the node budget. Where no
/// revisit-free path exists, a gradient walk that crosses visited cells to
/// the nearest unvisited one, with its revisits counted.
std::unique_ptr<CoveragePlanner> MakeWavefrontPlanner();
/// Boustrophedon along rows or columns (the grid's axes, whose angle is
/// optimised for the field), the best of its four start corners.
std::unique_ptr<CoveragePlanner> MakeSweepPlanner();

/// Parts of at most this many cells get the wavefront's exact search under
/// `auto`, beside the decomposition: bench/run's table of the search on
/// rectangles and L-shapes finishes within the default node budget up to
/// 39 cells, and larger parts ran it out.
inline constexpr int kExactSearchCells = 40;

/// Runs the planners `options.planner` names and returns the faster path;
/// `auto` runs the decomposition, and the wavefront search too on parts of
/// at most kExactSearchCells cells. `why` says which ran, which won and by
/// how much.
CellPath PlanCoverage(const CoverageProblem& problem,
                      const CoverageOptions& options, std::string* why);

/// The cells the search may start from: the `k` nearest to the entry (ties
/// by index), nearest first.
std::vector<int> StartCells(const CoverageProblem& problem, int k);
/// Wavefront potential of each problem cell (same order as problem.cells):
/// 4-connected BFS distance from the goal cell, the cell nearest the exit.
std::vector<int> WavefrontPotential(const CoverageProblem& problem);

/// Under `objective: turns`, what the planners add for each turn to its
/// flight: more than any transit or piece flight, so turns come first.
inline constexpr double kTurnWeightS = 1e4;
/// What a turn costs the planners' choices, s: turn_time_s, plus
/// kTurnWeightS under `objective: turns`.
double TurnCostS(const CoverageOptions& options);
/// What the planners compare paths by, s: the path's time, plus
/// kTurnWeightS a turn under `objective: turns`.
double PlanCostS(const CellPath& path, const CoverageOptions& options);

/// Turns of a cell path: direction changes between consecutive steps, a
/// reversal counted as two.
int CountTurns(const Grid& grid, const std::vector<int>& cells);
/// Fills turns, revisits, length and time of a path.
void Score(const CoverageProblem& problem, const CoverageOptions& options,
           CellPath* path);

}  // namespace fleetmap::planning
