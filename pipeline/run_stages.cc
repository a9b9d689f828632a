#include "pipeline/run_stages.h"

#include <chrono>
#include <functional>
#include <fstream>
#include <sstream>

#include "core/json_text.h"
#include "core/error.h"
#include "core/output_files.h"
#include "pipeline/output_root.h"
#include "core/process_memory.h"
#include "core/stopwatch.h"
#include "pipeline/capture_stage.h"
#include "pipeline/mosaic_stage.h"
#include "pipeline/plan_stage.h"
#include "pipeline/report_stage.h"
#include "pipeline/simulate_stage.h"
#include "reports/rounding.h"
#include "reports/summary_json.h"

namespace fleetmap::pipeline {

const std::vector<std::string>& StageNames() {
  static const std::vector<std::string> names = {"plan", "simulate", "capture", "mosaic", "report"};
  return names;
}

const std::vector<std::vector<std::string>>& StageOutputs() {
  static const std::vector<std::vector<std::string>> outputs = {
      {"plan"}, {"flight"}, {"images", "truth", "gcp_list.txt", "geo.txt"}, {"map"}, {"report"}};
  return outputs;
}

int StageIndex(const std::string& name) {
  const auto& n = StageNames();
  const auto it = std::find(n.begin(), n.end(), name);
  return it == n.end() ? -1 : static_cast<int>(it - n.begin());
}

nlohmann::json ReadEarlierJson(const std::filesystem::path& file) {
  try {
    std::ifstream in(file);
    if (in) return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
  }
  return nlohmann::json();
}

nlohmann::json ReadEarlierSummary(const std::filesystem::path& out) {
  return ReadEarlierJson(out / "summary.json");
}

nlohmann::json TimeStage(const std::function<nlohmann::json()>& body) {
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json steps = body();
  nlohmann::json t = {{"time_s", reports::Round(SecondsSince(t0), 3)},
                      {"peak_memory_mb", reports::Round(PeakMemoryMb(), 1)}};
  if (steps.is_object()) t.update(steps);
  return t;
}

void WriteSummaryAndTiming(const std::filesystem::path& out, const nlohmann::json& summary,
                           const nlohmann::json& timing, const std::string& digest) {
  // summary.json last: it is what marks the folder complete.
  WriteOwnedFile(out, "timing.json", JsonText(timing, 2) + "\n", digest);
  WriteOwnedFile(out, "summary.json", JsonText(summary, 2) + "\n", digest);
}

void MarkReplaced(const std::filesystem::path& out, int first, int last,
                  const std::string& digest) {
  // Refused before any work, not when the stage commits: each folder the
  // run will replace must be fleetmap's.
  for (int s = first; s <= last; ++s) {
    for (const std::string& entry : StageOutputs()[s]) CheckReplaceable(out, entry);
  }
  CheckReplaceable(out, "summary.json");
  CheckReplaceable(out, "timing.json");
  std::vector<std::string> replaced = {"timing.json"};
  for (int s = first; s < static_cast<int>(StageOutputs().size()); ++s) {
    for (const std::string& entry : StageOutputs()[s]) {
      if (s <= last || StateOf(out, entry, digest) != EntryState::kCurrent) {
        replaced.push_back(entry);
      }
    }
  }
  MarkStale(out, replaced);
  RemoveWritten(out, "summary.json");
}

nlohmann::json RunStages(const Config& config, int first, int last,
                         const std::filesystem::path& out, std::ostream& log) {
  enum { kPlan, kSimulate, kCapture, kMosaic, kReport };
  const std::string& digest = config.digest;
  nlohmann::json summary = {{"mission", reports::MissionSummary(config.mission)}};
  nlohmann::json timing = nlohmann::json::object();
  if (first > kPlan) {
    // What a rerun keeps must be this mission's, or it would mix two.
    const std::string rerun =
        "run every stage (without --from or --only) into " + out.string();
    const nlohmann::json earlier = ReadEarlierSummary(out);
    if (!earlier.is_object() || StateOf(out, "summary.json", digest) != EntryState::kCurrent) {
      throw Error("pipeline", (out / "summary.json").string() +
                                  ": missing, or made from another mission file; " + rerun);
    }
    for (int s = kPlan; s < first; ++s) {
      for (const std::string& entry : StageOutputs()[s]) {
        RequireCurrentOrAbsent(out, entry, digest, rerun);
      }
    }
    summary = earlier;
    const nlohmann::json earlier_timing = ReadEarlierJson(out / "timing.json");
    if (earlier_timing.is_object()) timing = earlier_timing;
  }
  MarkReplaced(out, first, last, digest);
  summary["mission_digest"] = digest;
  auto runs = [&](int stage) { return first <= stage && stage <= last; };
  // Each stage's wall time, its steps' times and the process's peak memory
  // after it, into timing.json.
  auto timed = [&](int stage, const std::function<nlohmann::json()>& body) {
    timing[StageNames()[stage]] = TimeStage(body);
  };
  auto save = [&] { WriteSummaryAndTiming(out, summary, timing, digest); };
  std::ostringstream quiet;  // the log of stages recomputed in memory
  const bool need_flight = runs(kCapture);
  const bool need_plan = runs(kSimulate) || need_flight;
  PlanOutcome plan;
  FlightOutcome flight;
  if (runs(kPlan)) {
    timed(kPlan, [&] {
      plan = RunPlanStage(config, out, log);
      return plan.timing;
    });
    summary["planning"] = plan.summary;
  } else if (need_plan) {
    plan = RunPlanStage(config, out, quiet, false);
  }
  if (runs(kSimulate)) {
    timed(kSimulate, [&] {
      flight = RunSimulateStage(config, plan, out, log);
      return nlohmann::json();
    });
    summary["flight"] = flight.summary;
  } else if (need_flight) {
    flight = RunSimulateStage(config, plan, out, quiet, false);
  }
  if (runs(kCapture)) {
    timed(kCapture, [&] {
      CaptureOutcome capture = RunCaptureStage(config, plan, flight, out, log);
      summary["imaging"] = capture.summary;
      summary["imaging"]["mission_digest"] = digest;
      return capture.timing;
    });
  }
  if (runs(kMosaic)) {
    timed(kMosaic, [&] {
      MosaicOutcome mosaic = RunMosaicStage(MissionMosaicInputs(config, out), config.mosaic, out,
                                            config.digest, log);
      summary["mosaic"] = mosaic.summary;
      return mosaic.timing;
    });
  }
  save();
  if (runs(kReport)) {
    timed(kReport, [&] {
      RunReportStage(config, out, log);
      return nlohmann::json();
    });
    save();
  }
  return summary;
}

}  // namespace fleetmap::pipeline
