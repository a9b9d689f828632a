#pragma once
#include <stdexcept>
#include <string>

namespace fleetmap {

/// What fleetmap's process returns; the README lists them for scripts.
enum class ExitCode {
  kOk = 0,
  kUsage = 1,        ///< the command line is wrong
  kBadInput = 2,     ///< a mission file, field file, photo folder or value
  kIo = 3,           ///< a file that cannot be read or written
  kStageFailed = 4,  ///< a stage could not do its work (a controller diverged, ...)
  kUnsafeFlight = 5, ///< the outputs are whole, but a simulated flight broke a safety rule
  kCheckFailed = 6,  ///< `check`: the outputs are whole, but the photos miss cells or are flagged
};

/// Where an error comes from, the first word of its message: what was read
/// (the mission file, the output folder, a file) or the stage that failed,
/// as the user knows them (`plan`, not the module's folder).
enum class ErrorSource {
  kConfig,    ///< the mission file, its field file, a value given
  kOutput,    ///< the output folder's rules
  kIo,        ///< a file that cannot be read or written
  kGeodesy,   ///< projections and polygon operations (GDAL, PROJ, GEOS)
  kPlan,
  kSimulate,
  kCapture,
  kMosaic,
  kReport,
  kCheck,
};
/// "config", "output", "io", "geodesy", "plan", "simulate", "capture",
/// "mosaic", "report", "check".
const char* ToString(ErrorSource source);

/// The one exception fleetmap throws for bad input or failed I/O. The message
/// names where it comes from and the offending value; `exit_code` is what the
/// CLI returns.
class Error : public std::runtime_error {
 public:
  Error(ErrorSource source, const std::string& message,
        ExitCode exit_code = ExitCode::kBadInput)
      : std::runtime_error(std::string(ToString(source)) + ": " + message),
        source_(source),
        message_(message),
        exit_code_(exit_code) {}
  ExitCode code() const { return exit_code_; }
  int exit_code() const { return static_cast<int>(exit_code_); }
  ErrorSource source() const { return source_; }
  /// The message without the source.
  const std::string& message() const { return message_; }

 private:
  ErrorSource source_;
  std::string message_;
  ExitCode exit_code_;
};

inline const char* ToString(ErrorSource source) {
  static constexpr const char* kNames[] = {"config",   "output",  "io",     "geodesy", "plan",
                                           "simulate", "capture", "mosaic", "report", "check"};
  return kNames[static_cast<int>(source)];
}

}  // namespace fleetmap
