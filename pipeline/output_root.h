#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/output_lock.h"

namespace fleetmap::pipeline {

/// The file in OUT that records what fleetmap wrote there: for each entry
/// (a stage folder such as `plan`, or a top-level file such as
/// `summary.json`) the mission digest that made it, whether it is stale, and
/// every file in it with its size and time. It is what lets a stage replace
/// its folder: fleetmap replaces only what this file says it wrote, unchanged.
inline constexpr const char* kOutputMarker = ".fleetmap.json";

/// The folder in OUT that a workflow keeps its logs in
/// (`workflow/Snakefile` writes `OUT/logs/<stage>.log`): fleetmap never
/// reads, replaces or removes it, so it does not make a new OUT non-empty.
inline constexpr const char* kLogsFolder = "logs";

/// Whether `folder` is a folder (not a link) holding nothing but folders: a
/// workflow makes the folders of the files it expects before fleetmap runs,
/// and there is nothing in them to lose.
bool HoldsNoFiles(const std::filesystem::path& folder);

/// Checks, before any work, that fleetmap may write into `out`. Refused
/// with fleetmap::Error (exit 2), naming the folder and the reason: `/`, the
/// home folder or the working folder; a folder holding any of `inputs` (the
/// mission file, field file, photo folder, GCP file) or being one; a
/// non-empty folder without fleetmap's marker (naming its first file; a
/// `kLogsFolder` folder, and folders that hold no files, leave it empty); a
/// marker that is not fleetmap's; another run writing into it (its lock,
/// output_lock.h, held). Then makes the folder, takes its lock and writes
/// the marker; the lock is held while the returned object lives.
[[nodiscard]] OutputLock ClaimOutputFolder(const std::filesystem::path& out,
                                           const std::vector<std::filesystem::path>& inputs);

/// fleetmap::Error (exit 2) unless OUT/<name> is absent, or fleetmap wrote
/// it and nothing in it has changed since: the message names the first file
/// that fleetmap did not write, or that was changed.
void CheckReplaceable(const std::filesystem::path& out, const std::string& name);

/// Records OUT/<name>, just written, as fleetmap's, made from the mission
/// with `digest`, and not stale. When the record cannot be written (a full
/// disk), OUT/<name> is removed before the error goes on: unrecorded, it
/// would block the next run.
void RecordWritten(const std::filesystem::path& out, const std::string& name,
                   const std::string& digest);

/// Keeps `result` (a stage's part of summary.json and its timing.json entry)
/// in the record of OUT/<name>, the stage's first output, so that a run
/// stopped later (killed, interrupted) resumes after the stage. Replacing
/// OUT/<name> drops it.
void RecordStageResult(const std::filesystem::path& out, const std::string& name,
                       const nlohmann::json& result);
/// The result recorded with OUT/<name>; null when there is none, or
/// OUT/<name> is not current for the mission with `digest`.
nlohmann::json RecordedStageResult(const std::filesystem::path& out, const std::string& name,
                                   const std::string& digest);

/// Marks the recorded entries among `names` as stale: a run is about to
/// replace them, and until it does they no longer match the mission.
void MarkStale(const std::filesystem::path& out, const std::vector<std::string>& names);

/// What OUT/<name> is, for the mission with `digest`.
enum class EntryState {
  kAbsent,        ///< not there
  kCurrent,       ///< fleetmap wrote it from this mission, unchanged since
  kStale,         ///< a later run that would have replaced it failed
  kOtherMission,  ///< fleetmap wrote it from another mission file
  kNotOurs,       ///< not recorded, or changed since fleetmap wrote it
};
EntryState StateOf(const std::filesystem::path& out, const std::string& name,
                   const std::string& digest);

/// fleetmap::Error (exit 2) unless OUT/<name> is absent or kCurrent: the
/// message names the folder, says why, and tells the user to `rerun`.
void RequireCurrentOrAbsent(const std::filesystem::path& out, const std::string& name,
                            const std::string& digest, const std::string& rerun);

/// Removes OUT/<name> and its record, after CheckReplaceable: for the
/// summary a run replaces, so that a failed run leaves none.
void RemoveWritten(const std::filesystem::path& out, const std::string& name);

/// Writes a top-level file OUT/<name> atomically (WriteFileAtomic) after
/// CheckReplaceable, and records it (RecordWritten).
void WriteOwnedFile(const std::filesystem::path& out, const std::string& name,
                    const std::string& content, const std::string& digest);

}  // namespace fleetmap::pipeline
