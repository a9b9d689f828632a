#include "pipeline/check_command.h"

#include <filesystem>
#include <sstream>

#include "core/digest.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "core/text_format.h"
#include "core/version.h"
#include "imaging/check/photo_check.h"
#include "imaging/mosaic/median.h"
#include "pipeline/check_outputs.h"
#include "pipeline/config/config.h"
#include "pipeline/mosaic_stage.h"
#include "pipeline/output_root.h"
#include "pipeline/plan_stage.h"
#include "pipeline/simulate_stage.h"
#include "planning/survey/photo_coverage.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;

// A photo folder named on the command line that is not one.
void RequireFolder(const std::string& dir) {
  std::error_code ec;
  const fs::file_status s = fs::status(dir, ec);
  if (ec || !fs::exists(s)) {
    throw Error(ErrorSource::kCheck, Printable(dir, 400) + ": no such folder (--images)");
  }
  if (!fs::is_directory(s)) {
    throw Error(ErrorSource::kCheck,
                Printable(dir, 400) + ": not a folder; --images takes a folder of photos");
  }
}

// --vehicles names vehicles of the mission.
void RequireVehicles(const CheckRequest& r, const std::optional<Config>& config) {
  if (r.vehicles.empty()) return;
  if (!config) {
    throw Error(ErrorSource::kCheck, "--vehicles: the re-fly plans need the mission file",
                ExitCode::kUsage);
  }
  std::string ids;
  for (const mission::Vehicle& v : config->mission.fleet) ids += (ids.empty() ? "" : ", ") + v.id;
  for (const std::string& id : r.vehicles) {
    bool found = false;
    for (const mission::Vehicle& v : config->mission.fleet) found = found || v.id == id;
    if (!found) {
      throw Error(ErrorSource::kCheck, "--vehicles: no vehicle '" + Printable(id) + "' in " +
                                           config->mission.source.string() + " (its vehicles: " +
                                           ids + ")");
    }
  }
}

// The mission (when given), the photo folders and what the check is made from.
CheckInputs ReadInputs(const CheckRequest& r) {
  CheckInputs in;
  if (r.images.empty()) {
    throw Error(ErrorSource::kCheck, "check: give the photos with --images DIR", ExitCode::kUsage);
  }
  std::string key = "check";
  if (!r.mission_path.empty()) {
    in.config = LoadConfig(r.mission_path);
    in.inputs = in.config->inputs;
    key += '\0' + in.config->digest;
  }
  RequireVehicles(r, in.config);
  for (const std::string& dir : r.images) {
    RequireFolder(dir);
    const imaging::MosaicInputs m = ImagesMosaicInputs(dir);
    in.folders.push_back({m.images, m.geo_file});
    in.inputs.push_back(m.images);
    std::error_code ec;
    if (fs::exists(m.geo_file, ec)) in.inputs.push_back(m.geo_file);
    key += '\0' + fs::weakly_canonical(dir, ec).string();
  }
  key += '\0' + std::to_string(r.height_m.value_or(0.0)) + '\0' + kVersion;
  for (const std::string& v : r.vehicles) key += '\0' + v;
  in.digest = DigestHex(key);
  return in;
}

// Heights from each photo's own height above take-off (DJI, senseFly XMP).
bool RelativeHeights(const imaging::PhotoSet& set, imaging::HeightSource* h) {
  for (const imaging::Photo& p : set.photos) {
    if (!p.has_relative_altitude) return false;
  }
  for (const imaging::Photo& p : set.photos) h->height_m.push_back(p.relative_altitude_m);
  h->how = "each photo's height above take-off (XMP)";
  return true;
}

// The ground in the photos' altitude datum: their altitudes against the
// plan's at the capture points they were taken at.
bool PlanHeights(const imaging::PhotoSet& set, const planning::SurveyPlan& plan,
                 const std::string& folder, imaging::HeightSource* h) {
  std::vector<planning::PhotoView> at;
  for (const imaging::Photo& p : set.photos) {
    planning::PhotoView v;
    v.position = p.gps.head<2>();
    at.push_back(v);
  }
  const double radius = planning::CaptureRadiusM(plan.grid);
  std::vector<double> ground;
  double nearest = INFINITY;
  for (const planning::CapturePoint& c : planning::MatchCapturePoints(plan, at)) {
    nearest = std::min(nearest, c.distance_m);
    if (c.nearest_photo >= 0 && c.distance_m <= radius) {
      ground.push_back(set.photos[c.nearest_photo].gps.z() - c.altitude_m);
    }
  }
  if (ground.empty()) {
    throw Error(ErrorSource::kCheck,
                Printable(folder, 400) + ": none of its " + std::to_string(set.photos.size()) +
                    " photos was taken at a capture point of the mission's plan (the nearest is " +
                    (std::isfinite(nearest) ? Fixed(nearest / 1000, 2) + " km" : "none") +
                    " from one): are they photos of another field?");
  }
  const double ground_z = imaging::Median(ground);
  for (const imaging::Photo& p : set.photos) h->height_m.push_back(p.gps.z() - ground_z);
  h->how = "their altitudes against the plan's at " + std::to_string(ground.size()) +
           " capture points (the ground at " + Fixed(ground_z, 1) + " m in their datum)";
  return true;
}

imaging::HeightSource Heights(const imaging::PhotoSet& set, const planning::SurveyPlan* plan,
                              const CheckRequest& r) {
  imaging::HeightSource h;
  if (r.height_m) {
    std::vector<double> alt;
    for (const imaging::Photo& p : set.photos) alt.push_back(p.gps.z());
    const double ground_z = imaging::Median(alt) - *r.height_m;
    for (const imaging::Photo& p : set.photos) {
      h.height_m.push_back(p.has_altitude ? p.gps.z() - ground_z : *r.height_m);
    }
    h.how = "--height-m " + Fixed(*r.height_m, 1) + " at the photos' median altitude";
    return h;
  }
  if (RelativeHeights(set, &h)) return h;
  if (plan && PlanHeights(set, *plan, r.images.front(), &h)) return h;
  throw Error(ErrorSource::kCheck,
              Printable(r.images.front(), 400) +
                  ": the photos' heights above the ground are unknown: they carry no height "
                  "above take-off (DJI or senseFly XMP); give the mission file, or --height-m");
}

// The photos as the plan's coverage sees them, in the mission's frame.
std::vector<planning::PhotoView> Views(const imaging::PhotoSet& set,
                                       const imaging::PhotoCheck& check) {
  std::vector<planning::PhotoView> views;
  for (size_t i = 0; i < set.photos.size(); ++i) {
    planning::PhotoView v;
    v.position = set.photos[i].gps.head<2>();
    v.usable = false;
    if (check.footprints[i]) {
      for (int k = 0; k < 4; ++k) v.corners[k] = check.footprints[i]->corners[k];
      v.usable = !check.quality[i].flagged();
    } else {
      v.corners.fill(v.position);
    }
    views.push_back(v);
  }
  return views;
}

// Photos whose footprints miss the field's bounds altogether are of another site.
void RequireOnField(const Config& config, const std::vector<planning::PhotoView>& views,
                    const std::string& folder) {
  const mission::Box field = config.mission.field.Bounds();
  for (const planning::PhotoView& v : views) {
    for (const mission::Utm& c : v.corners) {
      if (c.x() >= field.min.x() && c.x() <= field.max.x() && c.y() >= field.min.y() &&
          c.y() <= field.max.y()) {
        return;
      }
    }
  }
  throw Error(ErrorSource::kCheck, Printable(folder, 400) + ": no photo sees the field of " +
                                        config.mission.source.string() +
                                        ": are they photos of another field?");
}

// The plan's cells against the photos, and the flight that fills the gaps.
PlanComparison ComparePlan(const Config& config, const planning::NegotiationResult& negotiation,
                           const planning::SurveyPlan& plan,
                           const std::vector<planning::PhotoView>& views,
                           const std::vector<std::string>& only, std::ostream& log) {
  PlanComparison c;
  c.cells = planning::CheckCells(plan, config.grid, views);
  c.points = planning::MatchCapturePoints(plan, views);
  std::vector<int> again;
  for (const std::vector<int>* list : {&c.cells.missed, &c.cells.weak}) {
    for (int cell : *list) {
      const int owner = plan.grid.owner[cell];
      if (plan.grid.state[cell] != planning::CellState::kTarget || owner < 0) continue;
      const std::string& id = plan.vehicles[owner].id;
      if (only.empty() || std::find(only.begin(), only.end(), id) != only.end()) again.push_back(cell);
    }
  }
  std::sort(again.begin(), again.end());
  c.refly_cells = static_cast<int>(again.size());
  if (again.empty()) return c;
  try {
    c.refly = planning::PlanReflight(config.mission, plan, again, config.grid, config.coverage,
                                     SurveyLimitsOf(config));
    // Flown as `simulate` flies a plan: its photos must fill the gaps.
    std::ostringstream quiet;
    c.refly_flight =
        RunSimulateStage(config, PlanOutcome{negotiation, *c.refly, {}, {}}, {}, quiet, false).summary;
  } catch (const Error& e) {
    c.refly_problem = e.message();
    log << "warning: check: no re-fly plan: " << e.message() << "\n";
  }
  return c;
}

}  // namespace

int RunCheck(const CheckRequest& r, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckInputs in = ReadInputs(r);
  for (const std::string& w : in.config ? in.config->warnings : std::vector<std::string>()) {
    log << "warning: " << w << "\n";
  }
  const OutputLock lock = ClaimOutputFolder(r.out_dir, in.inputs);
  CheckReplaceable(r.out_dir, kCheckFolder);
  CheckResult res;
  res.timing["load_s"] = TimedS([&] {
    res.loaded = imaging::LoadCheckPhotos(
        in.folders, in.config ? std::optional(in.config->mission.frame) : std::nullopt,
        in.config && !in.config->mission.fleet.empty()
            ? std::optional(in.config->mission.fleet.front().camera)
            : std::nullopt);
  });
  const imaging::PhotoSet& set = res.loaded.set;
  for (const std::string& w : set.warnings) log << "warning: " << w << "\n";
  res.registration = imaging::RegisterPhotos(set, res.loaded.features);
  res.timing["match_s"] = res.registration.time_s;
  if (in.config) {
    res.timing["plan_s"] = TimedS([&] {
      std::ostringstream quiet;  // the plan stage's own lines are for `fleetmap plan`
      PlanOutcome planned = RunPlanStage(*in.config, r.out_dir, quiet, false);
      res.negotiation = std::move(planned.negotiation);
      res.plan = std::move(planned.survey);
    });
  }
  res.heights = Heights(set, res.plan ? &*res.plan : nullptr, r);
  res.photos = imaging::CheckPhotos(res.loaded, res.registration, res.heights, imaging::QualityLimits());
  res.timing["footprints_s"] = res.photos.footprints_s;
  res.timing["preview_s"] = res.photos.preview_s;
  if (in.config) {
    const std::vector<planning::PhotoView> views = Views(set, res.photos);
    RequireOnField(*in.config, views, r.images.front());
    res.timing["compare_s"] = TimedS([&] {
      res.comparison = ComparePlan(*in.config, res.negotiation, *res.plan, views, r.vehicles, log);
    });
  }
  res.timing["total_s"] = SecondsSince(t0);
  const nlohmann::json summary = WriteCheckOutputs(in, res, r.out_dir);
  return ReportCheck(res, summary, r.out_dir, log);
}

}  // namespace fleetmap::pipeline
