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
#include "pipeline/stage_table.h"
#include "reports/rounding.h"
#include "reports/summary_json.h"

namespace fleetmap::pipeline {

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

void MarkReplaced(const std::filesystem::path& out, Stage first, Stage last,
                  const std::string& digest) {
  // Refused before any work, not when the stage commits: each folder the
  // run will replace must be fleetmap's.
  for (const StageSpec& s : Stages()) {
    if (s.stage < first || s.stage > last) continue;
    for (const std::string& entry : s.outputs) CheckReplaceable(out, entry);
  }
  CheckReplaceable(out, "summary.json");
  CheckReplaceable(out, "timing.json");
  std::vector<std::string> replaced = {"timing.json"};
  for (const StageSpec& s : Stages()) {
    if (s.stage < first) continue;
    for (const std::string& entry : s.outputs) {
      if (s.stage <= last || StateOf(out, entry, digest) != EntryState::kCurrent) {
        replaced.push_back(entry);
      }
    }
  }
  MarkStale(out, replaced);
  RemoveWritten(out, "summary.json");
}

namespace {

// A rerun from a later stage keeps what the earlier stages left, which must
// be this mission's, or it would mix two: their summary and timing.
void ResumeFrom(const Config& config, Stage first, const std::filesystem::path& out,
                nlohmann::json* summary, nlohmann::json* timing) {
  const std::string& digest = config.digest;
  const std::string rerun = "run every stage (without --from or --only) into " + out.string();
  const nlohmann::json earlier = ReadEarlierSummary(out);
  if (!earlier.is_object() || StateOf(out, "summary.json", digest) != EntryState::kCurrent) {
    throw Error(ErrorSource::kOutput, (out / "summary.json").string() +
                                ": missing, or made from another mission file; " + rerun);
  }
  for (const StageSpec& s : Stages()) {
    if (s.stage >= first) break;
    for (const std::string& entry : s.outputs) RequireCurrentOrAbsent(out, entry, digest, rerun);
  }
  *summary = earlier;
  const nlohmann::json earlier_timing = ReadEarlierJson(out / "timing.json");
  if (earlier_timing.is_object()) *timing = earlier_timing;
}

// Whether a stage that does not run must still compute its values: a
// stage that runs takes them in memory, directly or through another.
bool NeededInMemory(Stage stage, Stage first, Stage last) {
  for (const StageSpec& s : Stages()) {
    if (s.stage < first || s.stage > last) continue;
    for (Stage n = s.stage; SpecOf(n).needs != n;) {
      n = SpecOf(n).needs;
      if (n == stage) return true;
    }
  }
  return false;
}

}  // namespace

nlohmann::json RunStages(const Config& config, Stage first, Stage last,
                         const std::filesystem::path& out, std::ostream& log) {
  const std::string& digest = config.digest;
  RunState state{config, out, log, {{"mission", reports::MissionSummary(config.mission)}}, {}, {}};
  nlohmann::json timing = nlohmann::json::object();
  if (first > Stage::kPlan) ResumeFrom(config, first, out, &state.summary, &timing);
  MarkReplaced(out, first, last, digest);
  state.summary["mission_digest"] = digest;
  for (const StageSpec& s : Stages()) {
    // The report reads the summary from OUT: it is written before it.
    if (s.stage == Stage::kReport) WriteSummaryAndTiming(out, state.summary, timing, digest);
    if (first <= s.stage && s.stage <= last) {
      timing[s.name] = TimeStage([&] { return s.run(state); });
    } else if (s.recompute && NeededInMemory(s.stage, first, last)) {
      s.recompute(state);
    }
  }
  if (last == Stage::kReport) WriteSummaryAndTiming(out, state.summary, timing, digest);
  return state.summary;
}

}  // namespace fleetmap::pipeline
