#include "pipeline/check_outputs.h"

#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/error.h"
#include "core/json_text.h"
#include "core/output_files.h"
#include "core/safe_name.h"
#include "core/stopwatch.h"
#include "core/text_format.h"
#include "mission/geoid.h"
#include "pipeline/mosaic_stage.h"
#include "pipeline/plan_stage.h"
#include "pipeline/report_stage.h"
#include "pipeline/staged_dir.h"
#include "planning/survey/check_export.h"
#include "planning/survey/plan_export.h"
#include "reports/rounding.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using reports::Round;

// The capture point nearest each photo and how far it is, m (-1: no plan).
struct PlanPoint {
  int point = -1;
  double distance_m = INFINITY;
};

std::vector<PlanPoint> NearestPoints(const CheckResult& res) {
  std::vector<PlanPoint> out(res.loaded.set.photos.size());
  if (!res.comparison) return out;
  for (size_t i = 0; i < res.loaded.set.photos.size(); ++i) {
    const std::vector<planning::CapturePoint>& points = res.comparison->points;
    for (size_t k = 0; k < points.size(); ++k) {
      const double d = (points[k].position - res.loaded.set.photos[i].gps.head<2>()).norm();
      if (d < out[i].distance_m) out[i] = {static_cast<int>(k), d};
    }
  }
  return out;
}

double CaptureRadius(const CheckResult& res) {
  return res.plan ? planning::CaptureRadiusM(res.plan->grid) : 0.0;
}

std::string FlagKinds(const imaging::PhotoQuality& q, const char* sep) {
  std::string s;
  for (const imaging::PhotoFlag& f : q.flags) s += (s.empty() ? "" : sep) + f.kind;
  return s;
}

std::string PhotosCsv(const CheckResult& res, const std::vector<PlanPoint>& near) {
  std::ostringstream s;
  s << "photo,lat_deg,lon_deg,altitude_m,height_m,heading_deg,gsd_cm,sharpness_ratio,level_ratio,"
       "motion_blur_px,tilt_deg,capture_point,capture_point_distance_m,cell,flags\n";
  for (size_t i = 0; i < res.loaded.set.photos.size(); ++i) {
    const imaging::Photo& p = res.loaded.set.photos[i];
    const auto& f = res.photos.footprints[i];
    const imaging::PhotoQuality& q = res.photos.quality[i];
    const mission::LatLon ll = res.loaded.set.frame.ToLatLon(p.gps.head<2>());
    s << CsvField(Printable(p.name, 200)) << "," << Fixed(ll.lat_deg, 8) << ","
      << Fixed(ll.lon_deg, 8) << "," << Fixed(p.gps.z(), 2) << ","
      << Fixed(res.heights.height_m[i], 2) << "," << (f ? Fixed(f->heading_deg, 1) : "") << ","
      << (f ? Fixed(f->gsd_m * 100, 2) : "") << "," << Fixed(q.sharpness_ratio, 3) << ","
      << Fixed(q.level_ratio, 3) << "," << (q.motion_blur_px >= 0 ? Fixed(q.motion_blur_px, 2) : "")
      << "," << (f ? Fixed(f->tilt_deg, 1) : "") << ",";
    if (near[i].point >= 0 && near[i].distance_m <= CaptureRadius(res)) {
      const planning::CapturePoint& c = res.comparison->points[near[i].point];
      s << c.vehicle << "#" << c.seq << "," << Fixed(near[i].distance_m, 2) << ","
        << (c.cell >= 0 ? res.plan->grid.CellName(c.cell) : "");
    } else {
      s << ",,";
    }
    s << "," << FlagKinds(q, ";") << "\n";
  }
  return s.str();
}

json FootprintsGeoJson(const CheckResult& res) {
  json features = json::array();
  for (size_t i = 0; i < res.loaded.set.photos.size(); ++i) {
    const auto& f = res.photos.footprints[i];
    if (!f) continue;
    const mission::Ring ring(f->corners.begin(), f->corners.end());
    const bool flagged = res.photos.quality[i].flagged();
    features.push_back(
        {{"type", "Feature"},
         {"properties", {{"photo", Printable(res.loaded.set.photos[i].name, 200)},
                         {"vehicle", flagged ? "flagged photos" : "photos"},
                         {"flags", FlagKinds(res.photos.quality[i], ",")}}},
         {"geometry", {{"type", "Polygon"},
                       {"coordinates", {planning::GeoJsonRing(ring, res.loaded.set.frame)}}}}});
  }
  return {{"type", "FeatureCollection"}, {"name", "footprints"}, {"features", features}};
}

json StripsJson(const std::vector<imaging::Strip>& strips) {
  json out = json::array();
  for (const imaging::Strip& s : strips) {
    out.push_back({{"photos", s.photos.size()},
                   {"heading_deg", Round(s.heading_deg, 1)},
                   {"length_m", Round(s.length_m, 1)},
                   {"front_overlap_median", reports::RoundOrNull(s.front_overlap_median, 3)},
                   {"front_overlap_min", reports::RoundOrNull(s.front_overlap_min, 3)},
                   {"side_overlap_median", reports::RoundOrNull(s.side_overlap_median, 3)}});
  }
  return out;
}

json PhotosJson(const CheckResult& res) {
  json flagged = json::array();
  std::map<std::string, int> counts;
  for (size_t i = 0; i < res.loaded.set.photos.size(); ++i) {
    const imaging::PhotoQuality& q = res.photos.quality[i];
    if (!q.flagged()) continue;
    json why = json::array();
    for (const imaging::PhotoFlag& f : q.flags) {
      why.push_back({{"kind", f.kind}, {"why", f.why}});
      ++counts[f.kind];
    }
    flagged.push_back({{"photo", Printable(res.loaded.set.photos[i].name, 200)}, {"flags", why}});
  }
  json skipped = json::array();
  for (const imaging::PhotoLeftOut& s : res.loaded.set.skipped) {
    skipped.push_back({{"photo", Printable(s.photo, 200)}, {"reason", s.reason}});
  }
  return {{"photos", res.loaded.set.photos.size()},
          {"photos_skipped", skipped},
          {"flagged_photos", flagged},
          {"flag_counts", counts},
          {"analysis_reduction", res.loaded.reduction},
          {"height_source", res.heights.how},
          {"strips", StripsJson(res.photos.strips)}};
}

json RefJson(const PlanComparison& c) {
  json r = {{"cells", c.refly_cells}};
  if (!c.refly_problem.empty()) r["problem"] = c.refly_problem;
  if (!c.refly) return r;
  json vehicles = json::array();
  for (const planning::VehiclePlan& v : c.refly->vehicles) {
    vehicles.push_back({{"id", v.id},
                        {"cells", v.cells},
                        {"altitude_m", Round(v.altitude_m, 1)},
                        {"sorties", v.sorties},
                        {"flight_time_s", Round(v.flight_time_s, 1)},
                        {"path_length_m", Round(v.path_length_m, 1)},
                        {"start_delay_s", Round(v.flight.start_delay_s, 1)}});
  }
  r["vehicles"] = vehicles;
  const json& f = c.refly_flight;
  r["simulated"] = {{"qos_flown", f.value("qos_flown", json())},
                    {"target_cells", f.value("target_cells", json())},
                    {"photographed_cells", f.value("photographed_cells", json())},
                    {"errors", f.value("errors", json::array())}};
  return r;
}

json PlanJson(const CheckResult& res, const std::vector<PlanPoint>& near) {
  const PlanComparison& c = *res.comparison;
  const planning::CellCheck& cells = c.cells;
  const double radius = CaptureRadius(res);
  json without = json::array(), off = json::array();
  for (const planning::CapturePoint& p : c.points) {
    if (p.nearest_photo >= 0 && p.distance_m <= radius) continue;
    const mission::LatLon ll = res.loaded.set.frame.ToLatLon(p.position);
    without.push_back({{"vehicle", p.vehicle}, {"seq", p.seq},
                       {"cell", p.cell >= 0 ? res.plan->grid.CellName(p.cell) : ""},
                       {"lat_deg", Round(ll.lat_deg, 8)},
                       {"lon_deg", Round(ll.lon_deg, 8)}});
  }
  for (size_t i = 0; i < near.size(); ++i) {
    if (near[i].distance_m > radius) off.push_back(Printable(res.loaded.set.photos[i].name, 200));
  }
  json names = {{"weak", json::array()}, {"missed", json::array()}};
  for (int i : cells.weak) names["weak"].push_back(res.plan->grid.CellName(i));
  for (int i : cells.missed) names["missed"].push_back(res.plan->grid.CellName(i));
  return {{"target_cells", cells.target_cells},
          {"covered_cells", cells.covered.size()},
          {"weak_cells", cells.weak.size()},
          {"missed_cells", cells.missed.size()},
          {"qos_checked", Round(cells.target_cells ? 1.0 * cells.covered.size() / cells.target_cells : 0.0, 4)},
          {"cells", names},
          {"capture_points", c.points.size()},
          {"capture_radius_m", Round(radius, 2)},
          {"capture_points_without_photo", without},
          {"photos_off_plan", off},
          {"refly", RefJson(c)}};
}

// Whether the flight needs flying again: cells missed or weak with a
// mission, flagged photos without.
bool Failed(const CheckResult& res) {
  if (res.comparison) return !res.comparison->cells.missed.empty() || !res.comparison->cells.weak.empty();
  for (const imaging::PhotoQuality& q : res.photos.quality) {
    if (q.flagged()) return true;
  }
  return false;
}

json SummaryJson(const CheckInputs& in, const CheckResult& res, const std::vector<PlanPoint>& near) {
  json check = PhotosJson(res);
  check["mission"] = in.config ? json(in.config->mission.name) : json();
  check["epsg"] = res.loaded.set.frame.epsg();
  if (res.photos.preview) {
    check["preview"] = {{"gsd_m", Round(res.photos.preview->gsd_m(), 3)},
                        {"width_px", res.photos.preview->image().cols},
                        {"height_px", res.photos.preview->image().rows}};
  }
  if (res.comparison) check["plan"] = PlanJson(res, near);
  check["result"] = Failed(res) ? (res.comparison ? "gaps" : "flagged") : "covered";
  return {{"check", check}};
}

void WriteRefly(const Config& config, const planning::SurveyPlan& refly, const fs::path& dir) {
  fs::create_directories(dir / "refly");
  for (const planning::VehiclePlan& v : refly.vehicles) WriteQgcPlans(config, v, dir / "refly");
  WriteFileAtomic(dir / "refly" / "paths.geojson",
                  planning::PathsGeoJson(refly, config.mission.field.elevation_m, mission::Geoid()));
}

// The flagged photos' previews for the page, PNG in base64.
std::map<std::string, std::string> Thumbnails(const CheckResult& res) {
  std::map<std::string, std::string> out;
  for (size_t i = 0; i < res.loaded.set.photos.size(); ++i) {
    if (!res.photos.quality[i].flagged() || res.loaded.set.photos[i].preview.empty()) continue;
    std::vector<unsigned char> png;
    cv::imencode(".png", res.loaded.set.photos[i].preview, png);
    out[Printable(res.loaded.set.photos[i].name, 200)] = Base64(png);
  }
  return out;
}

void WritePage(const CheckInputs& in, const CheckResult& res, const json& summary,
               const fs::path& dir) {
  reports::ReportInputs page;
  page.title = "fleetmap check: " + (in.config ? in.config->mission.name : FolderName(in.folders.front().images));
  page.summary = summary;
  page.timing = json::object();
  page.footprints = FootprintsGeoJson(res);
  if (res.comparison) {
    page.checked_cells = json::parse(planning::CheckedCellsGeoJson(
        res.plan->grid, res.comparison->cells, res.loaded.set.frame, false));
    if (res.comparison->refly) {
      page.paths = json::parse(planning::PathsGeoJson(
          *res.comparison->refly, in.config->mission.field.elevation_m, mission::Geoid()));
    }
  }
  page.mosaic = ReadMapOverlay(dir / "preview.tif");
  page.thumbnails_png_base64 = Thumbnails(res);
  LoadReportLibraries(&page);
  WriteFileAtomic(dir / "index.html", reports::HtmlReport(page));
}

}  // namespace

double TimedS(const std::function<void()>& body) {
  const auto t0 = std::chrono::steady_clock::now();
  body();
  return SecondsSince(t0);
}

json WriteCheckOutputs(const CheckInputs& in, const CheckResult& res, const fs::path& out) {
  StagedDir staged(out, kCheckFolder, in.digest);
  const fs::path& dir = staged.path();
  const std::vector<PlanPoint> near = NearestPoints(res);
  const json summary = SummaryJson(in, res, near);
  WriteFileAtomic(dir / "photos.csv", PhotosCsv(res, near));
  WriteFileAtomic(dir / "footprints.geojson", JsonText(FootprintsGeoJson(res), 1) + "\n");
  if (res.photos.preview) res.photos.preview->WriteCog(dir / "preview.tif", res.loaded.set.frame.Wkt());
  if (res.comparison) {
    const planning::Grid& grid = res.plan->grid;
    const planning::CellCheck& cells = res.comparison->cells;
    WriteFileAtomic(dir / "cells.geojson", planning::CheckedCellsGeoJson(grid, cells, res.loaded.set.frame, false));
    WriteFileAtomic(dir / "gaps.geojson", planning::CheckedCellsGeoJson(grid, cells, res.loaded.set.frame, true));
    WriteFileAtomic(dir / "gaps.kml", planning::GapsKml(grid, cells, res.loaded.set.frame));
    if (res.comparison->refly) WriteRefly(*in.config, *res.comparison->refly, dir);
  }
  WritePage(in, res, summary, dir);
  json timing = res.timing;
  for (auto& [k, v] : timing.items()) v = Round(v.get<double>(), 3);
  WriteFileAtomic(dir / "timing.json", JsonText(timing, 2) + "\n");
  // summary.json last: it marks the folder complete.
  WriteFileAtomic(dir / "summary.json", JsonText(summary, 2) + "\n");
  staged.Commit();
  return summary;
}

int ReportCheck(const CheckResult& res, const json& written, const fs::path& out,
                std::ostream& log) {
  const json& summary = written["check"];
  log << "check: " << res.loaded.set.photos.size() << " photos, " << summary["flagged_photos"].size()
      << " flagged";
  for (const auto& [kind, n] : summary["flag_counts"].items()) log << ", " << n << " " << kind;
  log << "; heights from " << res.heights.how << "\n";
  for (const json& f : summary["flagged_photos"]) {
    for (const json& why : f["flags"]) {
      log << "  " << f["photo"].get<std::string>() << ": " << why["kind"].get<std::string>() << ": "
          << why["why"].get<std::string>() << "\n";
    }
  }
  if (summary.contains("plan")) {
    const json& p = summary["plan"];
    log << "check: " << p["covered_cells"] << " of " << p["target_cells"] << " target cells covered, "
        << p["weak_cells"] << " weak, " << p["missed_cells"] << " missed; "
        << p["capture_points_without_photo"].size() << " of " << p["capture_points"]
        << " capture points without a photo, " << p["photos_off_plan"].size()
        << " photos off the plan\n";
    if (p["refly"].contains("vehicles")) {
      for (const json& v : p["refly"]["vehicles"]) {
        log << "  re-fly " << v["id"].get<std::string>() << ": " << v["cells"] << " cells, "
            << Fixed(v["flight_time_s"].get<double>() / 60, 1) << " min, in "
            << (out / kCheckFolder / "refly").string() << "\n";
      }
      const json& sim = p["refly"]["simulated"];
      log << "  re-fly flown in simulation: " << sim["photographed_cells"] << " of "
          << sim["target_cells"] << " gap cells photographed, " << sim["errors"].size()
          << " safety error(s)\n";
    }
  }
  log << "check: outputs in " << (out / kCheckFolder).string() << ", report "
      << (out / kCheckFolder / "index.html").string() << "\n";
  if (!Failed(res)) return 0;
  log << "error: check: " << (res.comparison ? "the photos do not cover the plan (the weak and "
                                               "missed cells are in check/gaps.geojson; fly "
                                               "check/refly/)"
                                             : "photos are flagged (check/summary.json)")
      << "\n";
  return static_cast<int>(ExitCode::kCheckFailed);
}

}  // namespace fleetmap::pipeline
