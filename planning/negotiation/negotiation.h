#pragma once
#include <string>
#include <vector>

#include "mission/mission.h"
#include "planning/coverage/grid_options.h"
#include "planning/negotiation/message_bus.h"
#include "planning/negotiation/negotiation_options.h"

namespace fleetmap::planning {

enum class NegotiationStatus {
  kAgreement,             ///< every participant accepted its share
  kInsufficientCapacity,  ///< agreed, but some share exceeds what it can fly
  kNoParticipants,        ///< no vehicle can take part
  kFailed,                ///< no agreement after every restart
};
std::string ToString(NegotiationStatus status);

/// One vehicle's outcome.
struct VehicleShare {
  std::string id;
  bool participated = false;
  std::vector<mission::Polygon> area;  ///< UTM metres
  double area_m2 = 0.0;
  double share = 0.0;        ///< area_m2 / field area
  double capacity_m2 = 0.0;  ///< what it said it can survey (its own figure)
  double utility = 0.0;      ///< its seed eq. 2 value of the agreed share
  std::string note;          ///< why it is out, or why it cannot fly its share
};

/// Result of the negotiation (seed §2).
struct NegotiationResult {
  NegotiationStatus status = NegotiationStatus::kFailed;
  std::string message;
  std::vector<VehicleShare> shares;  ///< in fleet order
  int rounds = 0;        ///< bargaining rounds of the successful session
  int messages = 0;      ///< all sessions, every point-to-point message
  long bytes = 0;        ///< encoded bytes of those messages
  int restarts = 0;      ///< aborts followed by a fresh start
  double time_s = 0.0;   ///< wall-clock compute time
  double simulated_time_s = 0.0;  ///< radio time, latency and timeouts
  double axis_angle_deg = 0.0;    ///< direction the cuts are measured along
  double field_area_m2 = 0.0;
  double union_area_m2 = 0.0;     ///< area of the union of all shares
  double overlap_area_m2 = 0.0;   ///< sum of pairwise overlaps
  std::vector<std::string> events;  ///< restarts, drop-outs, declines

  bool ok() const { return status == NegotiationStatus::kAgreement; }
};

/// Network conditions of the simulated radio.
struct NetworkOptions {
  double latency_s = 0.005;
  BusFaults faults;
};

/// Divides the field's flyable area between the fleet by negotiation.
/// Deterministic for given inputs.
NegotiationResult Negotiate(const mission::Mission& mission,
                            const GridOptions& grid,
                            const NegotiationOptions& options,
                            const NetworkOptions& network = {},
                            const CapacityModel& capacity = {});

}  // namespace fleetmap::planning
