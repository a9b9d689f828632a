#pragma once
#include <filesystem>

namespace fleetmap::pipeline {

/// The file in OUT whose lock keeps one run at a time in the folder; it
/// holds the running fleetmap's process id and command, for the message a
/// second run gets.
inline constexpr const char* kLockFile = ".fleetmap.lock";

/// An advisory lock (flock(2)) on OUT/kLockFile, held while the object
/// lives; the kernel releases it when the process ends, however it ends,
/// so a killed run leaves no lock behind.
class OutputLock {
 public:
  OutputLock() = default;
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

  /// Takes the lock of `out`, a folder that exists; fleetmap::Error (exit
  /// 2) at once, naming the run that holds it, when another run does.
  static OutputLock Take(const std::filesystem::path& out);

 private:
  explicit OutputLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace fleetmap::pipeline
