#pragma once
#include <functional>
#include <vector>

#include "mission/mission.h"

namespace fleetmap::planning {

/// QoS this close to the best is as good: how `angle_deg: auto` compares
/// its grids, searched and planned (PickPlan).
inline constexpr double kSameQos = 0.01;

/// The grid angles a field suggests: east, the flyable field's long axis and
/// the field's edges longer than a tenth of its perimeter, folded into
/// [0, pi/2), rad.
std::vector<double> CandidateGridAngles(const mission::Field& field,
                                        const std::vector<mission::Polygon>& flyable);

/// One grid angle as the search saw it.
struct AngleScore {
  double angle_rad = 0.0;
  double done_s = 0.0;  ///< the fleet's done time, take-off delays left out
  double qos = 0.0;     ///< photographed / target cells
};
/// Scores the grid at an angle (rad); done_s infinite where it cannot be planned.
using AngleScorer = std::function<AngleScore(double angle_rad)>;

/// What `angle_deg: auto`'s search scored and what it keeps.
struct AngleSearch {
  std::vector<AngleScore> scored;  ///< in the order tried
  /// The angles to plan in full: the field's candidates, then the best few
  /// searched angles among those that photograph as much, rad.
  std::vector<double> to_plan_rad;
  size_t field_angles = 0;  ///< how many of to_plan_rad are the field's
};

/// The grid angle search of `angle_deg: auto`: the field's candidates, every
/// `step_deg` over a quarter turn (a grid is the same a quarter turn on,
/// rows for columns), then every tenth of a step to half a step either side
/// of the best two, each scored by `score`. `step_deg` 0: the field's candidates alone.
AngleSearch SearchGridAngles(const std::vector<double>& field_angles_rad, double step_deg,
                             const AngleScorer& score);

}  // namespace fleetmap::planning
