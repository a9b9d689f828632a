#pragma once
#include <filesystem>
#include <string>

namespace fleetmap::pipeline {

/// A stage's output folder, built as OUT/.<name>.partial and renamed to
/// OUT/<name> by Commit(). Dropped without Commit() (an error, an exception),
/// it removes the partial folder, so a failed run leaves nothing that looks
/// complete. OUT must have been claimed (ClaimOutputFolder, output_root.h).
class StagedDir {
 public:
  /// `digest` identifies the mission the stage is made from; it goes into
  /// OUT's record at Commit().
  StagedDir(const std::filesystem::path& out_root, const std::string& name,
            const std::string& digest);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  /// Where to write the stage's files until Commit().
  const std::filesystem::path& path() const { return partial_; }
  /// Replaces OUT/<name> with the staged folder, if OUT/<name> is absent or
  /// fleetmap wrote it (CheckReplaceable: else fleetmap::Error, exit 2, and
  /// OUT/<name> is left as it was), and records it as written.
  void Commit();

 private:
  std::filesystem::path root_;
  std::string name_;
  std::string digest_;
  std::filesystem::path final_;
  std::filesystem::path partial_;
  bool committed_ = false;
};

}  // namespace fleetmap::pipeline
