#pragma once
#include <nlohmann/json.hpp>

#include "mission/mission.h"
#include "planning/negotiation.h"

namespace fleetmap::reports {

/// summary.json `mission`: name, seed, CRS and field figures.
nlohmann::json MissionSummary(const mission::Mission& mission);

/// summary.json `planning.negotiation` and `planning.vehicles[]`.
nlohmann::json NegotiationSummary(const planning::NegotiationResult& result);

}  // namespace fleetmap::reports
