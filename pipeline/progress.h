#pragma once
#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

#include "core/progress.h"

namespace fleetmap::pipeline {

/// Shows a long stage's progress: on a terminal one line rewritten in place
/// (percent, count, ETA) at most twice a second; otherwise plain lines at
/// every quarter, so that logs stay short.
class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& out, std::string label, std::string unit);
  /// The callback for the stage (thread-safe).
  ProgressFn Fn();

 private:
  void Update(long long done, long long total);

  std::ostream& out_;
  std::string label_, unit_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
  int last_quarter_ = 0;
  bool started_ = false;  ///< the clock starts at the first report
  std::mutex mutex_;
};

}  // namespace fleetmap::pipeline
