#pragma once
#include <string>

namespace fleetmap::planning {

/// Weights and limits of the alternate-offers negotiation (seed §2, eq. 2;
/// YAML section `negotiation`).
struct NegotiationOptions {
  double alpha = 1.0;     ///< reward per m^2 of the agent's own area
  double beta = 0.5;      ///< penalty per m^2 outside the field T0
  double gamma = 2.0;     ///< penalty per m^2 shared with another agent
  double phi = 5.0;       ///< penalty per m of distance start -> area
  double discount = 0.95; ///< Rubinstein discount factor per round, (0, 1)
  double reserve_fraction = 0.2;  ///< endurance kept back for the return
  int max_rounds = 200;   ///< abort and restart past this many rounds
  int max_restarts = 3;   ///< give up after this many restarts
  double timeout_s = 0.5; ///< simulated time an agent waits for a reply

  bool IsValid(std::string* why) const;
};

}  // namespace fleetmap::planning
