#include "pipeline/capture_stage.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "imaging/capture/capture_files.h"
#include "imaging/capture/ground_truth.h"
#include "imaging/capture/truth_raster.h"
#include "imaging/opencv_threads.h"
#include "core/output_files.h"
#include "pipeline/output_root.h"
#include "core/stopwatch.h"
#include "core/text_format.h"
#include "pipeline/progress.h"
#include "reports/rounding.h"
#include "pipeline/staged_dir.h"

namespace fleetmap::pipeline {
namespace {

constexpr double kTruthMarginM = 5.0;


// imaging.truth_gsd_m, or half the finest GSD of the fleet's photos (as
// flown: altitude layers may raise a vehicle), at least 1 mm.
double TruthGsdM(const Config& config, const PlanOutcome& plan) {
  if (config.imaging.truth_gsd_m) return *config.imaging.truth_gsd_m;
  double finest = 0.02;  // no vehicle flies: 1 cm, the former default
  bool any = false;
  for (const planning::VehiclePlan& vp : plan.survey.vehicles) {
    if (const mission::Vehicle* v = config.mission.FindVehicle(vp.id)) {
      const double gsd = v->camera.GsdAt(vp.altitude_m);
      finest = any ? std::min(finest, gsd) : gsd;
      any = true;
    }
  }
  return std::max(0.001, 0.5 * finest);
}

// Warnings with the numbers: photos that leave gaps between them, a GSD
// coarser than the map asks for, a truth coarser than the photos.
std::vector<std::string> CaptureWarnings(const Config& config, const PlanOutcome& plan) {
  std::vector<std::string> w;
  const planning::Grid& grid = plan.survey.grid;
  for (const planning::VehiclePlan& vp : plan.survey.vehicles) {
    const mission::Vehicle* v = config.mission.FindVehicle(vp.id);
    if (!v) continue;
    const mission::Footprint f = v->camera.FootprintAt(vp.altitude_m);
    const bool covers = (f.width_m >= grid.cell_w_m && f.height_m >= grid.cell_h_m) ||
                        (f.width_m >= grid.cell_h_m && f.height_m >= grid.cell_w_m);
    if (!covers) {
      w.push_back(vp.id + ": the photo footprint " + Fixed(f.width_m, 1) + " x " +
                  Fixed(f.height_m, 1) + " m at " + Fixed(vp.altitude_m, 0) +
                  " m is smaller than the grid cell " + Fixed(grid.cell_w_m, 1) + " x " +
                  Fixed(grid.cell_h_m, 1) + " m: the photos leave gaps between them");
    }
    const double gsd = v->camera.GsdAt(vp.altitude_m);
    if (config.mosaic.gsd_m && gsd > *config.mosaic.gsd_m * 1.0001) {
      w.push_back(vp.id + ": the GSD at " + Fixed(vp.altitude_m, 0) + " m is " +
                  Fixed(gsd * 100, 2) + " cm/px, coarser than mosaic.gsd_m = " +
                  Fixed(*config.mosaic.gsd_m * 100, 2) + " cm");
    }
    if (config.imaging.truth_gsd_m && *config.imaging.truth_gsd_m > gsd) {
      w.push_back(vp.id + ": imaging.truth_gsd_m = " + Fixed(*config.imaging.truth_gsd_m * 100, 2) +
                  " cm is coarser than the photos' " + Fixed(gsd * 100, 2) +
                  " cm/px: the photos will look blurred");
    }
  }
  return w;
}

// OpenDroneMap's project files, for OUT's top, beside images/.
struct ProjectFiles {
  std::string gcp_list, geo;
};

// What goes beside the photos: the truth's sidecars into `truth_dir`; and
// OpenDroneMap's gcp_list.txt and geo.txt, returned to be written once the
// folders are in place.
ProjectFiles WriteBesidePhotos(const Config& config, const imaging::GroundTruth& truth,
                               const std::vector<imaging::Shot>& shots,
                               const std::filesystem::path& truth_dir,
                               imaging::CaptureReport* report) {
  const mission::GeoFrame& frame = config.mission.frame;
  const double elevation_m = config.mission.field.elevation_m;
  WriteFileAtomic(truth_dir / "cameras.csv",
                  imaging::CamerasCsv(shots, frame, elevation_m));
  WriteFileAtomic(truth_dir / "markers.csv", imaging::MarkersCsv(truth, frame, elevation_m));
  ProjectFiles odm;
  odm.gcp_list = imaging::GcpList(truth, shots, config.imaging, frame, elevation_m,
                                  &report->gcp_observations);
  const control_sim::SensorOptions& gps = config.simulation.sensors;
  odm.geo = imaging::GeoTxt(shots, frame, elevation_m, gps.gps_sigma_m, gps.gps_vertical_sigma_m);
  return odm;
}

}  // namespace

std::vector<imaging::Shot> ShotsOf(const Config& config, const FlightOutcome& flight) {
  std::vector<imaging::Shot> shots;
  for (const control_sim::FlightLog& log : flight.fleet.vehicles) {
    const mission::Vehicle* v = config.mission.FindVehicle(log.vehicle);
    for (const control_sim::CaptureEvent& c : log.captures) {
      imaging::Shot s;
      s.vehicle = c.vehicle;
      s.index = c.index;
      s.t_s = c.t_s;
      s.camera = v ? v->camera : mission::Camera{};
      s.true_utm = c.true_utm;
      s.true_height_m = c.true_altitude_m;
      s.true_rpy = c.true_rpy;
      s.true_velocity = c.true_velocity;
      s.measured_utm = c.measured_utm;
      s.measured_height_m = c.measured_altitude_m;
      s.measured_rpy = c.measured_rpy;
      shots.push_back(s);
    }
  }
  return shots;
}

CaptureOutcome RunCaptureStage(const Config& config, const PlanOutcome& plan,
                               const FlightOutcome& flight, const std::filesystem::path& out,
                               std::ostream& log) {
  CaptureOutcome result;
  result.shots = ShotsOf(config, flight);
  std::vector<std::string> warnings = CaptureWarnings(config, plan);
  for (const std::string& w : warnings) log << "warning: " << w << "\n";
  const imaging::ScopedOpenCvThreads threads(config.imaging.threads);

  // The truth reaches beyond the field as far as a photo can see.
  double margin = 10.0;
  for (const planning::VehiclePlan& vp : plan.survey.vehicles) {
    if (const mission::Vehicle* v = config.mission.FindVehicle(vp.id)) {
      const mission::Footprint f = v->camera.FootprintAt(vp.altitude_m * 1.2);
      margin = std::max(margin, 0.5 * std::hypot(f.width_m, f.height_m) + 5.0);
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const imaging::GroundTruth truth(config.mission.field, config.imaging, config.mission.seed,
                                   margin);
  StagedDir images(out, "images", config.digest);
  StagedDir truth_dir(out, "truth", config.digest);
  double truth_time = 0.0;
  const double gsd = TruthGsdM(config, plan);
  // truth.tif covers the field and a little more; the photos see further,
  // but the map is judged inside the field.
  mission::Box extent = config.mission.field.Bounds();
  extent.min -= mission::Utm(kTruthMarginM, kTruthMarginM);
  extent.max += mission::Utm(kTruthMarginM, kTruthMarginM);
  const long long truth_w = static_cast<long long>(
      std::ceil((std::ceil(extent.max.x()) - std::floor(extent.min.x())) / gsd));
  const long long truth_h = static_cast<long long>(
      std::ceil((std::ceil(extent.max.y()) - std::floor(extent.min.y())) / gsd));
  if (config.imaging.write_truth) {
    log << "capture: ground truth " << truth_w << " x " << truth_h << " px at "
        << Fixed(gsd * 100, 1) << " cm\n";
    ProgressPrinter rows(log, "capture: truth.tif", "rows");
    imaging::WriteTruthGeoTiff(truth, extent, gsd, config.mission.frame.epsg(),
                               truth_dir.path() / "truth.tif", rows.Fn());
    truth_time = SecondsSince(t0);
  }
  ProgressPrinter progress(log, "capture", "photos");
  result.report = imaging::WritePhotos(truth, result.shots, config.imaging, config.mission.frame,
                                       config.mission.field.elevation_m, config.mission.seed,
                                       images.path(), progress.Fn());
  result.report.truth_time_s = truth_time;
  result.report.warnings = warnings;
  const ProjectFiles odm = WriteBesidePhotos(config, truth, result.shots, truth_dir.path(),
                                             &result.report);
  images.Commit();
  truth_dir.Commit();
  WriteOwnedFile(out, "gcp_list.txt", odm.gcp_list, config.digest);
  WriteOwnedFile(out, "geo.txt", odm.geo, config.digest);
  log << "capture: " << result.report.photos << " photos, "
      << Fixed(result.report.bytes / 1048576.0, 1) << " MiB, mean GSD "
      << Fixed(result.report.mean_gsd_m * 100, 2) << " cm/px, "
      << Fixed(result.report.render_time_s, 2) << " s; " << truth.markers().size()
      << " ground markers, " << result.report.gcp_observations << " GCP observations\n";

  nlohmann::json markers = nlohmann::json::array();
  int control = 0;
  for (const imaging::Marker& m : truth.markers()) control += m.control ? 1 : 0;
  result.summary = {
      {"photos", result.report.photos},
      {"bytes", result.report.bytes},
      {"mean_gsd_m", reports::Round(result.report.mean_gsd_m, 5)},
      {"truth", {{"written", config.imaging.write_truth},
                 {"gsd_m", gsd},
                 {"width_px", truth_w},
                 {"height_px", truth_h},
                 {"epsg", config.mission.frame.epsg()}}},
      {"markers", {{"control", control},
                   {"check", static_cast<int>(truth.markers().size()) - control}}},
      {"gcp_observations", result.report.gcp_observations},
      {"warnings", warnings}};
  result.timing = {{"truth_s", reports::Round(truth_time, 3)},
                   {"photos_s", reports::Round(result.report.render_time_s, 3)}};
  return result;
}

}  // namespace fleetmap::pipeline
