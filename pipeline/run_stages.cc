#include "pipeline/run_stages.h"

#include <chrono>
#include <functional>
#include <fstream>
#include <sstream>

#include "core/json_text.h"
#include "core/error.h"
#include "core/output_files.h"
#include "pipeline/interrupt.h"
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

// The keys of `after` that `before` does not hold as they are: what a stage
// added to the summary.
nlohmann::json Added(const nlohmann::json& before, const nlohmann::json& after) {
  nlohmann::json added = nlohmann::json::object();
  for (const auto& [key, value] : after.items()) {
    if (!before.contains(key) || before[key] != value) added[key] = value;
  }
  return added;
}

// The earlier stages' summary and timing from what each recorded when it
// completed: a run that was stopped (killed, interrupted, a full disk)
// left no summary.json, but the stages it finished are whole.
void ResumeFromRecords(const std::string& digest, Stage first, const std::filesystem::path& out,
                       nlohmann::json* summary, nlohmann::json* timing) {
  for (const StageSpec& s : Stages()) {
    if (s.stage >= first) break;
    const nlohmann::json result = RecordedStageResult(out, s.outputs.front(), digest);
    if (!result.is_object()) {
      const bool absent = StateOf(out, s.outputs.front(), digest) == EntryState::kAbsent;
      throw Error(ErrorSource::kOutput,
                  (out / s.outputs.front()).string() + (absent ? ": missing: the " : ": the ") +
                      s.name + " stage did not complete in this folder for this mission file; "
                      "resume from it (--from " + s.name + "), or run every stage");
    }
    summary->update(result.value("summary", nlohmann::json::object()));
    (*timing)[s.name] = result.value("timing", nlohmann::json::object());
  }
}

// A rerun from a later stage keeps what the earlier stages left, which must
// be this mission's, or it would mix two: their summary and timing.
void ResumeFrom(const Config& config, Stage first, const std::filesystem::path& out,
                nlohmann::json* summary, nlohmann::json* timing) {
  const std::string& digest = config.digest;
  const std::string rerun = "run every stage (without --from or --only) into " + out.string();
  for (const StageSpec& s : Stages()) {
    if (s.stage >= first) break;
    for (const std::string& entry : s.outputs) RequireCurrentOrAbsent(out, entry, digest, rerun);
  }
  const nlohmann::json earlier = ReadEarlierSummary(out);
  if (!earlier.is_object() || StateOf(out, "summary.json", digest) != EntryState::kCurrent) {
    ResumeFromRecords(digest, first, out, summary, timing);
    return;
  }
  *summary = earlier;
  const nlohmann::json earlier_timing = ReadEarlierJson(out / "timing.json");
  if (earlier_timing.is_object()) *timing = earlier_timing;
}

// Before the summary marks OUT complete: every stage folder this run wrote
// is still there as written. A folder removed under the run (rm -rf OUT)
// was made again by the later stages, and the run ended "complete".
void RequireWrittenStagesWhole(const std::string& digest, Stage first, Stage last,
                               const std::filesystem::path& out) {
  for (const StageSpec& s : Stages()) {
    if (s.stage < first || s.stage > last || s.stage == Stage::kReport) continue;
    const std::string& folder = s.outputs.front();
    if (StateOf(out, folder, digest) != EntryState::kCurrent) {
      throw Error(ErrorSource::kOutput,
                  (out / folder).string() + ": removed or changed while this run was writing into " +
                      out.string() + " (by another program?); run again",
                  ExitCode::kIo);
    }
  }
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
    if (s.stage == Stage::kReport) {
      RequireWrittenStagesWhole(digest, first, last, out);
      WriteSummaryAndTiming(out, state.summary, timing, digest);
    }
    if (first <= s.stage && s.stage <= last) {
      SetInterruptStage(s.name, "resume with fleetmap run " + config.inputs.front().string() +
                                    " -o " + out.string() + " --from " + s.name);
      const nlohmann::json before = state.summary;
      timing[s.name] = TimeStage([&] { return s.run(state); });
      RecordStageResult(out, s.outputs.front(),
                        {{"summary", Added(before, state.summary)}, {"timing", timing[s.name]}});
    } else if (s.recompute && NeededInMemory(s.stage, first, last)) {
      s.recompute(state);
    }
  }
  RequireWrittenStagesWhole(digest, first, last, out);
  if (last == Stage::kReport) WriteSummaryAndTiming(out, state.summary, timing, digest);
  return state.summary;
}

}  // namespace fleetmap::pipeline
