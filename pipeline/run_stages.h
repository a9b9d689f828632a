#pragma once
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "pipeline/config/config.h"
#include "pipeline/stage_table.h"

namespace fleetmap::pipeline {

/// A JSON file as an earlier run left it; null when there is none or it is
/// not valid JSON.
nlohmann::json ReadEarlierJson(const std::filesystem::path& file);
/// OUT/summary.json as an earlier run left it (ReadEarlierJson).
nlohmann::json ReadEarlierSummary(const std::filesystem::path& out);

/// Runs one stage and returns its timing.json entry: `time_s` (wall clock),
/// `peak_memory_mb` (the process's peak RSS after it) and the steps `body`
/// returns.
nlohmann::json TimeStage(const std::function<nlohmann::json()>& body);

/// Writes OUT/timing.json, then OUT/summary.json, as made from `digest`.
/// summary.json holds results only, the same bytes on every run with the
/// same mission and seed; wall-clock times and memory are in timing.json.
void WriteSummaryAndTiming(const std::filesystem::path& out, const nlohmann::json& summary,
                           const nlohmann::json& timing, const std::string& digest);

/// Before a run writes into `out`: refuses (fleetmap::Error, exit 2) a stage
/// folder it runs, or a summary, that fleetmap did not write; marks what it
/// replaces (the stages from
/// `first` on that it runs, the later ones that are not of `digest`, and
/// timing.json) as stale, and removes summary.json, so that a run that fails
/// leaves no summary and says which folders no longer match.
void MarkReplaced(const std::filesystem::path& out, Stage first, Stage last,
                  const std::string& digest);

/// Runs stages `first`..`last` (Stages()) into `out`, a
/// claimed output folder (ClaimOutputFolder), and returns the new
/// summary.json (also written). Stages before `first` that a running stage
/// needs in memory (the plan and the flights for capture) are recomputed
/// without writing: they are deterministic, so they equal what is on disk.
/// With `first` > 0, OUT/summary.json and the stage folders before `first`
/// must come from this mission file (Config::digest), or it is an Error
/// naming the folder.
nlohmann::json RunStages(const Config& config, Stage first, Stage last,
                         const std::filesystem::path& out, std::ostream& log);

}  // namespace fleetmap::pipeline
