#include "pipeline/run_stages.h"

#include <sys/resource.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "mission/error.h"
#include "mission/output_files.h"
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

int StageIndex(const std::string& name) {
  const auto& n = StageNames();
  const auto it = std::find(n.begin(), n.end(), name);
  return it == n.end() ? -1 : static_cast<int>(it - n.begin());
}

nlohmann::json ReadEarlierSummary(const std::filesystem::path& out) {
  try {
    std::ifstream in(out / "summary.json");
    if (in) return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
  }
  return nlohmann::json();
}

nlohmann::json RunStages(const Config& config, const std::string& digest, int first, int last,
                         const std::filesystem::path& out, std::ostream& log) {
  enum { kPlan, kSimulate, kCapture, kMosaic, kReport };
  nlohmann::json summary = {{"mission", reports::MissionSummary(config.mission)}};
  if (first > kPlan) {
    const nlohmann::json earlier = ReadEarlierSummary(out);
    if (!earlier.is_object() || earlier.value("mission_digest", "") != digest) {
      throw Error("pipeline", (out / "summary.json").string() +
                                  ": missing, or made from another mission file; run every "
                                  "stage (without --from or --only) into " + out.string());
    }
    summary = earlier;
  }
  summary["mission_digest"] = digest;
  nlohmann::json timing = summary.value("timing", nlohmann::json::object());
  auto runs = [&](int stage) { return first <= stage && stage <= last; };
  // Each stage's wall time and the process's peak memory after it.
  auto timed = [&](int stage, auto&& body) {
    const auto t0 = std::chrono::steady_clock::now();
    body();
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    timing[StageNames()[stage]] = {
        {"time_s", reports::Round(
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                       3)},
        {"peak_memory_mb", reports::Round(usage.ru_maxrss / 1024.0, 1)}};
  };
  auto save = [&] {
    summary["timing"] = timing;
    WriteFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  };
  std::ostringstream quiet;  // the log of stages recomputed in memory
  const bool need_flight = runs(kCapture);
  const bool need_plan = runs(kSimulate) || need_flight;
  PlanOutcome plan;
  FlightOutcome flight;
  if (runs(kPlan)) {
    timed(kPlan, [&] { plan = RunPlanStage(config, out, log); });
    summary["planning"] = plan.summary;
  } else if (need_plan) {
    plan = RunPlanStage(config, out, quiet, false);
  }
  if (runs(kSimulate)) {
    timed(kSimulate, [&] { flight = RunSimulateStage(config, plan, out, log); });
    summary["flight"] = flight.summary;
  } else if (need_flight) {
    flight = RunSimulateStage(config, plan, out, quiet, false);
  }
  if (runs(kCapture)) {
    timed(kCapture, [&] {
      summary["imaging"] = RunCaptureStage(config, plan, flight, out, log).summary;
      summary["imaging"]["mission_digest"] = digest;
    });
  }
  if (runs(kMosaic)) {
    timed(kMosaic, [&] {
      summary["mosaic"] = RunMosaicStage(MissionMosaicInputs(config, out), config.mosaic, out, log);
    });
  }
  save();
  if (runs(kReport)) {
    timed(kReport, [&] { RunReportStage(config, out, log); });
    save();
  }
  return summary;
}

}  // namespace fleetmap::pipeline
