#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

#include "imaging/capture/capture.h"
#include "pipeline/config/config.h"
#include "pipeline/plan_stage.h"
#include "pipeline/simulate_stage.h"

namespace fleetmap::pipeline {

/// What the capture stage produced.
struct CaptureOutcome {
  std::vector<imaging::Shot> shots;
  imaging::CaptureReport report;
  nlohmann::json summary;  ///< summary.json `imaging`
  nlohmann::json timing;   ///< timing.json `capture`'s steps: `truth_s`, `photos_s`
};

/// The shots of the simulated flights: the true pose and what the sensors
/// read at every camera trigger.
std::vector<imaging::Shot> ShotsOf(const Config& config, const FlightOutcome& flight);

/// Renders the ground truth and every photo and makes OUT an OpenDroneMap
/// project: OUT/images/ (the photos, <vehicle>_<nnn>.jpg, alone), OUT/truth/
/// (truth.tif, cameras.csv, markers.csv), then OUT/gcp_list.txt and
/// OUT/geo.txt. Warns about photo gaps and coarse GSD. Throws
/// fleetmap::Error when an output cannot be written; then the folders are
/// left as they were.
CaptureOutcome RunCaptureStage(const Config& config, const PlanOutcome& plan,
                               const FlightOutcome& flight, const std::filesystem::path& out,
                               std::ostream& log);

}  // namespace fleetmap::pipeline
