#include "pipeline/report_stage.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <numbers>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/error.h"
#include "mission/geo_frame.h"
#include "core/output_files.h"
#include "pipeline/output_root.h"
#include "pipeline/run_stages.h"
#include "pipeline/stage_table.h"
#include "planning/survey/plan_export.h"
#include "reports/colour_ramp.h"
#include "reports/flight_tables.h"
#include "reports/html_report.h"
#include "reports/report_tables.h"
#include "pipeline/staged_dir.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kOverviewWidth = 1600;

std::string ReadText(const fs::path& p, bool required) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    if (required) {
      throw Error(ErrorSource::kReport, p.string() + ": cannot open (run the earlier stages first, or "
                                         "install the package that provides it)");
    }
    return "";
  }
  return std::string(std::istreambuf_iterator<char>(in), {});
}

json ReadJson(const fs::path& p) {
  const std::string text = ReadText(p, false);
  if (text.empty()) return json::object();
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw Error(ErrorSource::kReport, p.string() + ": not valid JSON: " + e.what());
  }
}

}  // namespace

std::string Base64(const std::vector<unsigned char>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = (bytes[i] << 16) | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) f.push_back(c);
  return f;
}

// The flight logs at 1 Hz.
std::vector<reports::VehicleSeries> ReadSeries(const Config& config, const fs::path& dir) {
  std::vector<reports::VehicleSeries> out;
  for (const mission::Vehicle& v : config.mission.fleet) {
    std::ifstream in(dir / (v.id + ".csv"));
    std::string line;
    if (!in || !std::getline(in, line)) continue;
    const std::vector<std::string> cols = SplitCsv(line);
    auto col = [&](const char* name) {
      for (size_t i = 0; i < cols.size(); ++i) {
        if (cols[i] == name) return static_cast<int>(i);
      }
      return -1;
    };
    const int ct = col("time_s"), ca = col("alt_m"), cs = col("speed_mps"), cb = col("battery_pct"),
              ce = col("error_m"), cwe = col("wind_east_mps"), cwn = col("wind_north_mps"),
              csortie = col("sortie");
    if (std::min({ct, ca, cs, cb, ce, cwe, cwn}) < 0) continue;
    reports::VehicleSeries s;
    s.vehicle = v.id;
    double next = 0.0;
    int sortie = 1;
    while (std::getline(in, line)) {
      const std::vector<std::string> f = SplitCsv(line);
      if (f.size() != cols.size()) continue;
      const double t = std::atof(f[ct].c_str());
      if (csortie >= 0 && std::atoi(f[csortie].c_str()) > sortie) {
        sortie = std::atoi(f[csortie].c_str());
        s.sortie_starts_s.push_back(std::round(t * 10) / 10);
      }
      if (t < next) continue;
      next = t + 1.0;
      s.time_s.push_back(std::round(t * 10) / 10);
      s.altitude_m.push_back(std::atof(f[ca].c_str()));
      s.speed_mps.push_back(std::atof(f[cs].c_str()));
      s.battery_pct.push_back(std::atof(f[cb].c_str()));
      s.error_m.push_back(std::atof(f[ce].c_str()));
      s.wind_mps.push_back(std::hypot(std::atof(f[cwe].c_str()), std::atof(f[cwn].c_str())));
    }
    out.push_back(std::move(s));
  }
  return out;
}

// Photo footprints from cameras.csv (true pose, nominal rectangle).
json Footprints(const Config& config, const fs::path& csv) {
  json fc = {{"type", "FeatureCollection"}, {"features", json::array()}};
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line)) return fc;
  const std::vector<std::string> cols = SplitCsv(line);
  auto col = [&](const char* name) {
    for (size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int cv = col("vehicle"), ce = col("true_easting_m"), cn = col("true_northing_m"),
            ch = col("true_height_m"), cy = col("true_yaw_deg"), ci = col("image");
  if (std::min({cv, ce, cn, ch, cy, ci}) < 0) return fc;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = SplitCsv(line);
    if (f.size() != cols.size()) continue;
    const mission::Vehicle* v = config.mission.FindVehicle(f[cv]);
    if (!v) continue;
    const mission::Footprint fp = v->camera.FootprintAt(std::atof(f[ch].c_str()));
    const double heading = std::atof(f[cy].c_str()) * std::numbers::pi / 180.0;
    const Eigen::Vector2d fwd(std::sin(heading), std::cos(heading));  // east, north
    const Eigen::Vector2d right(fwd.y(), -fwd.x());
    const Eigen::Vector2d c(std::atof(f[ce].c_str()), std::atof(f[cn].c_str()));
    mission::Ring corners;
    for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      corners.push_back(c + right * (a * fp.width_m / 2) + fwd * (b * fp.height_m / 2));
    }
    const json ring = planning::GeoJsonRing(corners, config.mission.frame);
    fc["features"].push_back({{"type", "Feature"},
                              {"properties", {{"vehicle", f[cv]}, {"image", f[ci]}}},
                              {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
  }
  return fc;
}

// The raster's corners in degrees (south, west, north, east), through the
// GeoFrame of its UTM zone: fleetmap writes every map in one.
bool LatLonBounds(GDALDataset& ds, double bounds[4]) {
  const OGRSpatialReference* srs = ds.GetSpatialRef();
  double gt[6];
  if (!srs || ds.GetGeoTransform(gt) != CE_None) return false;
  const char* code = srs->GetAuthorityCode(nullptr);
  const int epsg = code ? std::atoi(code) : 0;
  const bool north = epsg > 32600 && epsg <= 32660;
  if (!north && !(epsg > 32700 && epsg <= 32760)) return false;
  const mission::GeoFrame frame = mission::GeoFrame::ForZone(epsg % 100, north);
  double s = 90, w = 180, n = -90, e = -180;
  const int cols = ds.GetRasterXSize(), rows = ds.GetRasterYSize();
  for (auto [px, py] : {std::pair{0, 0}, {cols, 0}, {0, rows}, {cols, rows}}) {
    const mission::LatLon ll = frame.ToLatLon(
        mission::Utm(gt[0] + px * gt[1] + py * gt[2], gt[3] + px * gt[4] + py * gt[5]));
    s = std::min(s, ll.lat_deg);
    n = std::max(n, ll.lat_deg);
    w = std::min(w, ll.lon_deg);
    e = std::max(e, ll.lon_deg);
  }
  bounds[0] = s;
  bounds[1] = w;
  bounds[2] = n;
  bounds[3] = e;
  return true;
}

// A raster at most kOverviewWidth wide (GDAL reads its overviews), turned
// into BGRA by `colour`, as a PNG overlay. Nothing when there is no such
// file or it has no georeference.
template <typename Colour>
reports::Overlay ReadOverlay(const fs::path& tif, int bands, GDALDataType type, Colour colour) {
  reports::Overlay overlay;
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(tif.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds || ds->GetRasterCount() < bands || !LatLonBounds(*ds, overlay.bounds)) return overlay;
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  const int ow = std::min(w, kOverviewWidth);
  const int oh = std::max(1, static_cast<int>(std::lround(static_cast<double>(h) * ow / w)));
  const int depth = type == GDT_Float32 ? CV_32F : CV_8U;
  cv::Mat pixels(oh, ow, CV_MAKETYPE(depth, bands));
  int order[4] = {3, 2, 1, 4};  // BGRA from RGBA; band 1 alone otherwise
  if (bands == 1) order[0] = 1;
  if (ds->RasterIO(GF_Read, 0, 0, w, h, pixels.data, ow, oh, type, bands, order,
                   static_cast<GSpacing>(pixels.elemSize()),
                   static_cast<GSpacing>(pixels.step[0]), static_cast<GSpacing>(pixels.elemSize1()),
                   nullptr) != CE_None) {
    return overlay;
  }
  std::vector<unsigned char> png;
  cv::imencode(".png", colour(pixels), png);
  overlay.png_base64 = Base64(png);
  return overlay;
}

}  // namespace

reports::Overlay ReadMapOverlay(const fs::path& tif) {
  return ReadOverlay(tif, 4, GDT_Byte, [](const cv::Mat& m) { return m; });
}

namespace {

// The map and its vegetation index, coloured from its 2nd to 98th
// percentile, as overlays.
void Overlays(const fs::path& map_dir, const json& summary, reports::ReportInputs* in) {
  in->mosaic = ReadMapOverlay(map_dir / "mosaic.tif");
  const json v = summary.value("/mosaic/vegetation_index"_json_pointer, json::object());
  const double low = v.value("p2", 0.0), high = v.value("p98", 1.0);
  in->vegetation = ReadOverlay(map_dir / "vegetation.tif", 1, GDT_Float32, [&](const cv::Mat& m) {
    return reports::ColourIndex(m, low, high);
  });
}

// The geofences of every vehicle's .plan as GeoJSON: each inclusion
// polygon, and the exclusions (the no-fly zones, the same in every plan)
// once. Vehicles without a .plan are left out.
json Geofences(const fs::path& plan_dir, const json& paths) {
  json features = json::array();
  bool zones_done = false;
  for (const json& f : paths.value("features", json::array())) {
    const std::string vehicle = f.value("/properties/vehicle"_json_pointer, std::string());
    const json plan = ReadJson(plan_dir / (vehicle + ".plan"));
    const json polygons = plan.value("/geoFence/polygons"_json_pointer, json::array());
    bool had_zone = false;
    for (const json& p : polygons) {
      const bool inclusion = p.value("inclusion", true);
      if (!inclusion && zones_done) continue;
      had_zone = had_zone || !inclusion;
      json ring = json::array();
      for (const json& c : p.value("polygon", json::array())) ring.push_back({c[1], c[0]});
      if (ring.empty()) continue;
      ring.push_back(ring.front());
      features.push_back({{"type", "Feature"},
                          {"properties", {{"vehicle", inclusion ? vehicle : ""}, {"inclusion", inclusion}}},
                          {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
    }
    zones_done = zones_done || had_zone;
  }
  return {{"type", "FeatureCollection"}, {"features", features}};
}

// Leaflet (its icons too, as data: URIs) and Chart.js from Debian's
// packages, inlined so that the page works offline.
}  // namespace

void LoadReportLibraries(reports::ReportInputs* in) {
  const fs::path js = "/usr/share/javascript";
  in->leaflet_js = ReadText(js / "leaflet" / "leaflet.js", true);
  in->leaflet_css = ReadText(js / "leaflet" / "leaflet.css", true);
  for (const char* icon : {"layers-2x.png", "layers.png", "marker-icon.png"}) {
    const std::string bytes = ReadText(js / "leaflet" / "images" / icon, false);
    if (bytes.empty()) continue;
    const std::string uri =
        "data:image/png;base64," + Base64(std::vector<unsigned char>(bytes.begin(), bytes.end()));
    const std::string ref = std::string("images/") + icon;
    for (size_t at = in->leaflet_css.find(ref); at != std::string::npos;
         at = in->leaflet_css.find(ref, at + uri.size())) {
      in->leaflet_css.replace(at, ref.size(), uri);
    }
  }
  in->chart_js = ReadText(js / "chart.js" / "chart.min.js", true);
}

namespace {

// OUT/summary.json and OUT/timing.json, the first required.
void ReadSummary(const fs::path& out, reports::ReportInputs* in) {
  in->summary = ReadJson(out / "summary.json");
  if (in->summary.empty()) {
    throw Error(ErrorSource::kReport, (out / "summary.json").string() +
                              ": missing; run fleetmap run (or plan, simulate, capture, mosaic) "
                              "into this folder first");
  }
  in->timing = ReadJson(out / "timing.json");
}

// index.html and the tables as CSV; `report` is committed by the caller.
void WritePage(const reports::ReportInputs& in, const fs::path& dir) {
  WriteFileAtomic(dir / "index.html", reports::HtmlReport(in));
  WriteFileAtomic(dir / "timing.csv", reports::TimingCsv(in.timing, in.stages));
  if (in.summary.contains("mosaic")) {
    WriteFileAtomic(dir / "mosaic_quality.csv", reports::MosaicQualityCsv(in.summary));
  }
}

}  // namespace

void RunReportStage(const Config& config, const fs::path& out, std::ostream& log) {
  // A report of another mission's outputs, or of folders a failed run left
  // stale, would describe what no one flew.
  const std::string rerun = "run fleetmap run " + config.mission.source.string() + " -o " +
                            out.string() + " to make them again";
  RequireCurrentOrAbsent(out, "summary.json", config.digest, rerun);
  for (const StageSpec& stage : Stages()) {
    for (const std::string& entry : stage.outputs) {
      if (entry != "report") RequireCurrentOrAbsent(out, entry, config.digest, rerun);
    }
  }
  reports::ReportInputs in;
  in.title = "fleetmap report: " + config.mission.name;
  in.stages = StageNames();
  ReadSummary(out, &in);
  in.partition = ReadJson(out / "plan" / "partition.geojson");
  in.paths = ReadJson(out / "plan" / "paths.geojson");
  in.footprints = Footprints(config, out / "truth" / "cameras.csv");
  in.fences = Geofences(out / "plan", in.paths);
  in.missed_cells = ReadJson(out / "flight" / "missed_cells.geojson");
  in.series = ReadSeries(config, out / "flight");
  Overlays(out / "map", in.summary, &in);
  in.table_a1 = reports::TableA1FromCsv(ReadText(out / "flight" / "table_a1.csv", false));
  LoadReportLibraries(&in);
  StagedDir report(out, "report", config.digest);
  WritePage(in, report.path());
  WriteFileAtomic(report.path() / "partition.csv", reports::PartitionCsv(in.summary));
  WriteFileAtomic(report.path() / "paths.csv", reports::PathsCsv(in.summary));
  const std::string metrics = ReadText(out / "flight" / "metrics.csv", false);
  if (!metrics.empty()) WriteFileAtomic(report.path() / "flight_metrics.csv", metrics);
  report.Commit();
  log << "report: " << (out / "report" / "index.html").string() << "\n";
}

void RunMapReport(const fs::path& out, const std::string& digest, const std::string& name,
                  std::ostream& log) {
  reports::ReportInputs in;
  in.title = "fleetmap map: " + name;
  in.stages = StageNames();
  ReadSummary(out, &in);
  Overlays(out / "map", in.summary, &in);
  LoadReportLibraries(&in);
  StagedDir report(out, "report", digest);
  WritePage(in, report.path());
  report.Commit();
  log << "report: " << (out / "report" / "index.html").string() << "\n";
}

}  // namespace fleetmap::pipeline
