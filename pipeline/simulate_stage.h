#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "control_sim/flight.h"
#include "pipeline/config/config.h"
#include "pipeline/plan_stage.h"

namespace fleetmap::pipeline {

/// What the simulate stage produced.
struct FlightOutcome {
  control_sim::FleetFlight fleet;
  nlohmann::json summary;  ///< summary.json `flight`
};

/// Flies every plan in simulation and writes OUT/flight/ (<vehicle>.csv,
/// metrics.csv). Throws fleetmap::Error (exit 4) when a controller diverges;
/// then nothing is written.
/// With `write` false it only computes (deterministic, like the plan).
FlightOutcome RunSimulateStage(const Config& config, const PlanOutcome& plan,
                               const std::filesystem::path& out, std::ostream& log,
                               bool write = true);

}  // namespace fleetmap::pipeline
