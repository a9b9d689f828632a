#pragma once
#include <nlohmann/json.hpp>

#include "mission/mission.h"
#include "planning/negotiation.h"
#include "planning/survey_plan.h"

namespace fleetmap::reports {

/// summary.json `mission`: name, seed, CRS and field figures.
nlohmann::json MissionSummary(const mission::Mission& mission);

/// summary.json `planning.negotiation` and `planning.vehicles[]`.
nlohmann::json NegotiationSummary(const planning::NegotiationResult& result);

/// Adds the coverage plan to a NegotiationSummary: `qos`, `grid`,
/// `total_turns`, `planning_time_s`, `min_separation_m`, `warnings`, and per
/// vehicle `altitude_m`, `cells`, `turns`, `revisits`, `path_length_m`,
/// `planner`, `planner_reason`, `optimal`, `planning_time_s`,
/// `flight_time_s`, `endurance_s`.
void AddSurveySummary(const planning::SurveyPlan& plan, nlohmann::json* planning);

}  // namespace fleetmap::reports
