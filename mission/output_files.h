#pragma once
#include <filesystem>
#include <string>

namespace fleetmap {

/// Writes `content` to `path` atomically: a temporary file beside it, then a
/// rename, so a reader never sees half a file. Throws fleetmap::Error (exit
/// code 3) naming the path and the system error, e.g. a full disk.
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::string& content);

/// Creates `dir` if needed and checks that a file can be made in it, so that
/// a run fails at once, not after minutes of work. Throws fleetmap::Error
/// (exit code 3) naming the folder and the system error.
void CheckWritableDir(const std::filesystem::path& dir);

/// "; the disk is full (N KiB free)" when the file system holding `path` has
/// almost no space left, else "": for errors of libraries that only say a
/// write failed.
std::string DiskFullHint(const std::filesystem::path& path);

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

}  // namespace fleetmap
