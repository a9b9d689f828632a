#include "pipeline/stage_table.h"

#include "pipeline/mosaic_stage.h"
#include "pipeline/report_stage.h"

namespace fleetmap::pipeline {
namespace {

using nlohmann::json;

json RunPlan(RunState& s) {
  s.plan = RunPlanStage(s.config, s.out, s.log);
  s.summary["planning"] = s.plan.summary;
  return s.plan.timing;
}

json RunSimulate(RunState& s) {
  s.flight = RunSimulateStage(s.config, s.plan, s.out, s.log);
  s.summary["flight"] = s.flight.summary;
  return json();
}

json RunCapture(RunState& s) {
  CaptureOutcome capture = RunCaptureStage(s.config, s.plan, s.flight, s.out, s.log);
  s.summary["imaging"] = capture.summary;
  s.summary["imaging"]["mission_digest"] = s.config.digest;
  return capture.timing;
}

json RunMosaic(RunState& s) {
  MosaicOutcome mosaic = RunMosaicStage(MissionMosaicInputs(s.config, s.out), s.config.mosaic,
                                        s.out, s.config.digest, s.log);
  s.summary["mosaic"] = mosaic.summary;
  return mosaic.timing;
}

json RunReport(RunState& s) {
  RunReportStage(s.config, s.out, s.log);
  return json();
}

// The log of stages recomputed in memory is not the user's to read.
void RecomputePlan(RunState& s) {
  std::ostream quiet(nullptr);
  s.plan = RunPlanStage(s.config, s.out, quiet, false);
}

void RecomputeFlight(RunState& s) {
  std::ostream quiet(nullptr);
  s.flight = RunSimulateStage(s.config, s.plan, s.out, quiet, false);
}

}  // namespace

const std::vector<StageSpec>& Stages() {
  static const std::vector<StageSpec> stages = {
      {Stage::kPlan, "plan", "Negotiate the partition and plan coverage paths", {"plan"}, RunPlan,
       RecomputePlan, Stage::kPlan},
      {Stage::kSimulate, "simulate", "Fly every plan in simulation under wind", {"flight"},
       RunSimulate, RecomputeFlight, Stage::kPlan},
      {Stage::kCapture, "capture", "Render the photos each vehicle takes",
       {"images", "truth", "gcp_list.txt", "geo.txt"}, RunCapture, {}, Stage::kSimulate},
      {Stage::kMosaic, "mosaic", "Stitch the photos into a GeoTIFF field map", {"map"}, RunMosaic,
       {}, Stage::kMosaic},
      {Stage::kReport, "report", "Write the HTML report and CSV tables", {"report"}, RunReport, {},
       Stage::kReport},
  };
  return stages;
}

const StageSpec& SpecOf(Stage stage) { return Stages()[static_cast<size_t>(stage)]; }

const StageSpec* FindStage(const std::string& name) {
  for (const StageSpec& s : Stages()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::vector<std::string> StageNames() {
  std::vector<std::string> names;
  for (const StageSpec& s : Stages()) names.push_back(s.name);
  return names;
}

std::string StageListing() {
  std::string text;
  for (const StageSpec& s : Stages()) {
    text += s.name;
    for (const std::string& o : s.outputs) text += "\t" + o;
    text += "\n";
  }
  return text;
}

}  // namespace fleetmap::pipeline
