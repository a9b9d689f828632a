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

/// Throws fleetmap::Error (exit code 3): "cannot write PATH: WHAT".
[[noreturn]] void ThrowWriteError(const std::filesystem::path& path, const std::string& what);

}  // namespace fleetmap
