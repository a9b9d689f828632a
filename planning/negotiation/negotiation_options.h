#pragma once
#include <map>
#include <string>

namespace fleetmap::planning {

/// Weights and limits of the alternate-offers negotiation (seed §2, eq. 2;
/// YAML section `negotiation`).
struct NegotiationOptions {
  double alpha = 1.0;     ///< reward per m^2 of the agent's own area
  double beta = 0.5;      ///< penalty per m^2 outside the field T0
  double gamma = 0.5;     ///< penalty per m^2 shared with another agent, < alpha
  double phi = 5.0;       ///< penalty per m of distance start -> area
  double discount = 0.95; ///< Rubinstein discount factor per round, (0, 1)
  double reserve_fraction = 0.2;  ///< endurance kept back for the return
  int max_rounds = 200;   ///< abort and restart past this many rounds
  int max_restarts = 3;   ///< give up after this many restarts
  double timeout_s = 0.5; ///< simulated time an agent waits for a reply
  /// Vehicle id -> factor on its capacity estimate: each agent's correction
  /// of its own figure after its coverage plan disagreed with it (set by
  /// PlanFleet, not read from YAML).
  std::map<std::string, double> capacity_scale;
  /// How the survey is flown, for the capacity estimate (set by the plan
  /// stage from simulation.max_accel_mps2 and coverage.photo_hold_s, not
  /// read from YAML): from rest to rest between photos, and the stop at each.
  double survey_accel_mps2 = 2.0;
  double photo_stop_s = 1.2;

  bool IsValid(std::string* why) const;
};

}  // namespace fleetmap::planning
