#pragma once
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "pipeline/capture_stage.h"
#include "pipeline/config/config.h"
#include "pipeline/plan_stage.h"
#include "pipeline/simulate_stage.h"

namespace fleetmap::pipeline {

/// The stages of a mission, in the order they run.
enum class Stage { kPlan, kSimulate, kCapture, kMosaic, kReport };

/// What a run hands from stage to stage: the values in memory and the
/// summary being built.
struct RunState {
  const Config& config;
  const std::filesystem::path& out;
  std::ostream& log;
  nlohmann::json summary;
  PlanOutcome plan;
  FlightOutcome flight;
};

/// One stage: its name (the CLI's subcommand, timing.json's key), what
/// it writes in OUT, and how it runs.
struct StageSpec {
  Stage stage;
  std::string name;
  std::string help;  ///< one line, for the CLI
  /// Its entries in OUT, its folder first. The capture makes OUT an
  /// OpenDroneMap project: images/ holds only the photos, with
  /// gcp_list.txt and geo.txt beside it, and the ground truth in truth/.
  std::vector<std::string> outputs;
  /// Runs it into OUT: writes its outputs and its part of `summary`, and
  /// returns its steps for timing.json.
  std::function<nlohmann::json(RunState&)> run;
  /// For a stage whose values a later stage takes in memory (the plan, the
  /// flights): computes them without writing. Empty for the others, whose
  /// outputs the later stages read from OUT.
  std::function<void(RunState&)> recompute;
  /// The stage whose values this one takes in memory; itself when none.
  Stage needs;
};

/// Every stage, in order.
const std::vector<StageSpec>& Stages();
/// The row of `stage`.
const StageSpec& SpecOf(Stage stage);
/// The stage named `name`; nullptr when there is none.
const StageSpec* FindStage(const std::string& name);
/// The stages' names, in order.
std::vector<std::string> StageNames();
/// `fleetmap --list-stages`: a line a stage, its name and its outputs
/// separated by tabs, for the workflow to check itself against.
std::string StageListing();

}  // namespace fleetmap::pipeline
