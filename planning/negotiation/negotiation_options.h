#pragma once
#include <map>
#include <string>

#include "core/option_schema.h"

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
  /// The options' table: keys, ranges, defaults, meanings.
  static const OptionSchema<NegotiationOptions>& Schema();
  /// Every option in its range (Schema), gamma below alpha; the reason in
  /// `*why` otherwise.
  bool IsValid(std::string* why) const;
};

/// Vehicle id -> factor on its capacity estimate: each agent's correction
/// of its own figure after its coverage plan disagreed with it (PlanFleet).
using CapacityScale = std::map<std::string, double>;

/// What each agent's capacity estimate assumes, set by the planner from the
/// other stages' options, not read from the mission file's `negotiation`:
/// how the survey is flown (from rest to rest between photos, the stop at
/// each) and the corrections so far.
struct CapacityModel {
  double survey_accel_mps2 = 2.0;  ///< simulation.max_accel_mps2
  double photo_stop_s = 1.2;       ///< coverage.photo_hold_s and the settling
  CapacityScale scale;
};

}  // namespace fleetmap::planning
