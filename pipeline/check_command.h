#pragma once
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace fleetmap::pipeline {

/// What `fleetmap check` is asked.
struct CheckRequest {
  std::string mission_path;         ///< "": the photo checks alone
  std::vector<std::string> images;  ///< photo folders, any vehicle's photos mixed
  std::string out_dir = "out";
  std::optional<double> height_m;   ///< the flight's height above the ground, when nothing else says
  std::vector<std::string> vehicles;  ///< re-fly plans for these only; empty: every vehicle
};

/// Checks the photos against the mission's plan (or alone) and writes
/// OUT/check/. Returns 0 when the photos cover the plan (without a mission:
/// when no photo is flagged), ExitCode::kCheckFailed when they do not.
int RunCheck(const CheckRequest& request, std::ostream& log);

}  // namespace fleetmap::pipeline
