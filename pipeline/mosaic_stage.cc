#include "pipeline/mosaic_stage.h"

#include <iomanip>
#include <sstream>

#include "core/json_text.h"
#include "core/output_files.h"
#include "core/text_format.h"
#include "pipeline/progress.h"
#include "reports/mosaic_summary.h"
#include "pipeline/staged_dir.h"

namespace fleetmap::pipeline {
namespace {

// `name` in the photo folder, else, when the folder is an OpenDroneMap
// project's images/, beside it in the project (where ODM reads it).
std::filesystem::path ProjectFile(const std::filesystem::path& images, const std::string& name) {
  std::error_code ec;
  if (std::filesystem::exists(images / name, ec)) return images / name;
  std::filesystem::path abs = std::filesystem::weakly_canonical(images, ec);
  if (ec) abs = images;
  if (abs.filename().empty()) abs = abs.parent_path();
  if (abs.filename() == "images" && std::filesystem::exists(abs.parent_path() / name, ec)) {
    return abs.parent_path() / name;
  }
  return images / name;  // absent: nothing is read
}

}  // namespace

std::string FolderName(const std::filesystem::path& images) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path abs = fs::weakly_canonical(images, ec);
  if (ec) abs = images;
  if (abs.filename().empty()) abs = abs.parent_path();
  if (abs.filename() == "images" && abs.has_parent_path()) abs = abs.parent_path();
  return Printable(abs.filename().string(), 80);
}

imaging::MosaicInputs ImagesMosaicInputs(const std::filesystem::path& images) {
  imaging::MosaicInputs in;
  in.images = images;
  in.gcp_file = ProjectFile(images, "gcp_list.txt");
  in.geo_file = ProjectFile(images, "geo.txt");
  in.markers_file = ProjectFile(images, "truth/markers.csv");
  return in;
}

imaging::MosaicInputs MissionMosaicInputs(const Config& config, const std::filesystem::path& out) {
  imaging::MosaicInputs in;
  in.images = out / "images";
  in.gcp_file = out / "gcp_list.txt";
  in.geo_file = out / "geo.txt";
  in.markers_file = out / "truth" / "markers.csv";
  if (!config.mission.fleet.empty()) in.camera = config.mission.fleet.front().camera;
  in.survey_photos_only = true;
  mission::Box clip = config.mission.field.Bounds();
  clip.min -= mission::Utm(10, 10);
  clip.max += mission::Utm(10, 10);
  in.clip = clip;
  in.area = config.mission.field.Flyable();
  return in;
}

MosaicOutcome RunMosaicStage(const imaging::MosaicInputs& inputs,
                             const imaging::MosaicOptions& options,
                             const std::filesystem::path& out, const std::string& digest,
                             std::ostream& log) {
  StagedDir map(out, "map", digest);
  ProgressPrinter matching(log, "mosaic: matching", "pairs");
  ProgressPrinter composing(log, "mosaic: composing", "blocks");
  const imaging::MosaicReport r = imaging::BuildMosaic(inputs, options, map.path() / "mosaic.tif",
                                                       matching.Fn(), composing.Fn());
  for (const std::string& w : r.warnings) log << "warning: " << w << "\n";
  const nlohmann::json summary = reports::MosaicSummary(r);
  WriteFileAtomic(map.path() / "quality.json", JsonText(summary, 2) + "\n");
  map.Commit();
  const imaging::BundleResult& b = r.bundle;
  log << "mosaic: " << b.registered << " of " << r.photos.photos.size() << " photos registered, "
      << b.components << " component(s), " << b.pairs_matched << " pairs ("
      << b.pairs_rejected_geotag << " rejected by the geotags), " << b.observations
      << " observations; reprojection " << Fixed(b.reprojection_rms_px, 2) << " px RMS, GPS residual "
      << Fixed(b.gps_residual_rms_m, 2) << " m\n";
  log << "  tie points " << (b.free_heights ? "each at its own height" : "on the plane") << ": "
      << Fixed(b.free_heights_sigma_px, 3) << " px per degree of freedom with their heights free, "
      << Fixed(b.plane_sigma_px, 3) << " on the plane; " << r.seam_ties.added << " of "
      << r.seam_ties.tried << " seam points tied";
  if (r.seam_ties.added > 0) {
    log << ", the block adjusted with them to " << Fixed(r.seam_ties.adjusted_rms_px, 3)
        << " px RMS";
  }
  log << "\n";
  log << "  ground: the " << (r.ground.used ? "surface" : "plane") << ", " << r.ground.reason;
  if (!r.ground.surface.empty()) log << "; relief " << Fixed(r.ground.relief_m, 2) << " m";
  log << "\n";
  log << "  map " << r.ortho.width_px << " x " << r.ortho.height_px << " px at "
      << Fixed(r.ortho.gsd_m * 100, 2) << " cm, coverage " << Fixed(r.ortho.coverage_pct, 1)
      << " %, seams " << Fixed(r.quality.seams_px.rms, 2) << " px RMS ("
      << r.quality.seams_px.count << " of " << r.quality.seam_samples << " samples measured)";
  if (r.has_markers) {
    log << ", checkpoints " << Fixed(r.quality.checkpoints_m.rms, 3) << " m RMS ("
        << Fixed(r.quality.checkpoints_m.rms / r.ortho.gsd_m, 1) << " GSD, "
        << r.quality.checkpoints_m.count << " found)";
  }
  log << "\n  " << Fixed(r.timing.total_s, 2) << " s: features " << Fixed(r.timing.features_s, 2)
      << ", matching " << Fixed(r.timing.matching_s, 2) << ", bundle "
      << Fixed(r.timing.bundle_s, 2) << ", ground " << Fixed(r.timing.ground_s, 2)
      << " (seam tie points " << Fixed(r.timing.seam_ties_s, 2) << "), map "
      << Fixed(r.timing.compose_s, 2) << " (seams " << Fixed(r.ortho.seam_finder.time_s, 2)
      << "), COG "
      << Fixed(r.timing.cog_s, 2) << ", vegetation index " << Fixed(r.timing.vegetation_s, 2)
      << ", quality " << Fixed(r.timing.quality_s, 2) << "\n";
  log << "  peak memory after features " << Fixed(r.timing.features_peak_mb, 0) << " MB, matching "
      << Fixed(r.timing.matching_peak_mb, 0) << ", bundle " << Fixed(r.timing.bundle_peak_mb, 0)
      << ", ground " << Fixed(r.timing.ground_peak_mb, 0) << ", map "
      << Fixed(r.timing.map_peak_mb, 0) << "\n";
  return {summary, reports::MosaicTimingJson(r.timing)};
}

}  // namespace fleetmap::pipeline
