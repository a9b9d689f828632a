#pragma once
#include <nlohmann/json.hpp>

#include "mission/mission.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::reports {

/// summary.json `mission`: name, seed, CRS and field figures.
nlohmann::json MissionSummary(const mission::Mission& mission);

/// summary.json `planning.negotiation` and `planning.vehicles[]`.
nlohmann::json NegotiationSummary(const planning::NegotiationResult& result);

/// Adds the coverage plan to a NegotiationSummary: `qos`, `grid`,
/// `total_turns`, `min_separation_m`, `warnings`, and per vehicle
/// `altitude_m`, `cells`, `turns`, `revisits`, `path_length_m`, `planner`,
/// `planner_reason`, `optimal`, `flight_time_s`, `endurance_s`.
/// Wall-clock times are not in the summary, which must be the same bytes on
/// every run: they go to timing.json through PlanningTiming.
void AddSurveySummary(const planning::SurveyPlan& plan, nlohmann::json* planning);

/// timing.json `plan`'s steps: `negotiation_s`, `coverage_s` and per vehicle
/// `vehicle_coverage_s`, wall-clock seconds.
nlohmann::json PlanningTiming(const planning::NegotiationResult& negotiation,
                              const planning::SurveyPlan& plan);

}  // namespace fleetmap::reports
