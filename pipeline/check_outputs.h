#pragma once
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "imaging/check/photo_check.h"
#include "pipeline/config/config.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/photo_coverage.h"

namespace fleetmap::pipeline {

/// The folder in OUT that `check` writes, and replaces whole.
inline constexpr const char* kCheckFolder = "check";

/// What a check reads.
struct CheckInputs {
  std::optional<Config> config;                 ///< the mission, when given
  std::vector<imaging::PhotoFolder> folders;
  std::vector<std::filesystem::path> inputs;    ///< every file and folder read
  std::string digest;                           ///< of all of them, and the options
};

/// The photos against the mission's plan.
struct PlanComparison {
  planning::CellCheck cells;
  std::vector<planning::CapturePoint> points;
  std::optional<planning::SurveyPlan> refly;    ///< none when nothing is to be flown again
  nlohmann::json refly_flight;                  ///< the re-fly plan flown in simulation (`flight` of summary.json)
  int refly_cells = 0;
  std::string refly_problem;                    ///< why there is no re-fly plan, "" when there is
};

/// Everything a check found.
struct CheckResult {
  imaging::CheckPhotoSet loaded;
  planning::NegotiationResult negotiation;
  std::optional<planning::SurveyPlan> plan;
  imaging::Registration registration;
  imaging::HeightSource heights;
  imaging::PhotoCheck photos;
  std::optional<PlanComparison> comparison;
  nlohmann::json timing = nlohmann::json::object();  ///< seconds of each step
};

/// Seconds `body` takes.
double TimedS(const std::function<void()>& body);

/// OUT/check/: summary.json, timing.json, photos.csv, footprints.geojson,
/// preview.tif, index.html and, with a mission, cells.geojson,
/// gaps.geojson, gaps.kml and refly/<vehicle>.plan; staged and committed
/// whole. Returns what summary.json holds.
nlohmann::json WriteCheckOutputs(const CheckInputs& in, const CheckResult& res,
                                 const std::filesystem::path& out);

/// The check's lines on the log from its `summary` (WriteCheckOutputs's),
/// and its exit code.
int ReportCheck(const CheckResult& res, const nlohmann::json& summary,
                const std::filesystem::path& out, std::ostream& log);

}  // namespace fleetmap::pipeline
