#pragma once
#include <filesystem>
#include <ostream>

#include "pipeline/config/config.h"
#include <nlohmann/json.hpp>

#include "planning/negotiation/negotiation.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::pipeline {

/// What the plan stage produced.
struct PlanOutcome {
  planning::NegotiationResult negotiation;
  planning::SurveyPlan survey;
  nlohmann::json summary;  ///< summary.json `planning`
  nlohmann::json timing;   ///< timing.json `plan`'s steps
};

/// Negotiates the partition, plans every vehicle's coverage and writes
/// OUT/plan/ (partition.geojson, paths.geojson, waypoints.csv,
/// <vehicle>.plan, mission.kml). Throws fleetmap::Error when no usable plan
/// exists; then nothing is written.
/// With `write` false it only computes (for a later stage rerun with
/// `fleetmap run --from`): the plan is deterministic, so it equals the one on
/// disk.
PlanOutcome RunPlanStage(const Config& config, const std::filesystem::path& out,
                         std::ostream& log, bool write = true);

/// What the packs and the simulated flight allow the plans of `config`.
planning::SurveyLimits SurveyLimitsOf(const Config& config);

/// One QGroundControl .plan per sortie of `v` into `dir`: <id>.plan, or
/// <id>_sortie1.plan, <id>_sortie2.plan, ... when the packs need several.
void WriteQgcPlans(const Config& config, const planning::VehiclePlan& v,
                   const std::filesystem::path& dir);

}  // namespace fleetmap::pipeline
