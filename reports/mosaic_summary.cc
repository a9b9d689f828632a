#include "reports/mosaic_summary.h"

#include "reports/rounding.h"

namespace fleetmap::reports {
namespace {

using nlohmann::json;

// The brightness each camera's fitted vignetting leaves in the image
// corners (1 = none found or removed).
json VignettingCorners(const imaging::OrthoResult& o) {
  json out = json::array();
  for (const imaging::Vignetting& v : o.vignetting) out.push_back(Round(v.Corner(), 3));
  return out;
}

json NotInMap(const std::vector<imaging::PhotoLeftOut>& photos) {
  json out = json::array();
  for (const imaging::PhotoLeftOut& p : photos) {
    out.push_back({{"photo", p.photo}, {"reason", p.reason}});
  }
  return out;
}

json StatsJson(const imaging::ErrorStats& s, int decimals) {
  return {{"count", s.count},
          {"mean", Round(s.mean, decimals)},
          {"rms", Round(s.rms, decimals)},
          {"p95", Round(s.p95, decimals)},
          {"max", Round(s.max, decimals)}};
}

// Each marker found in the map, and how far from where it was surveyed.
json MarkersJson(const imaging::MosaicQuality& q) {
  json markers = json::array();
  for (const imaging::MarkerCheck& m : q.markers) {
    json j = {{"name", m.marker.name},
              {"kind", m.marker.control ? "control" : "check"},
              {"found", m.found},
              {"score", Round(m.score, 3)}};
    if (m.found) {
      j["error_east_m"] = Round(m.error_m.x(), 4);
      j["error_north_m"] = Round(m.error_m.y(), 4);
      j["error_m"] = Round(m.error_m.norm(), 4);
    }
    markers.push_back(j);
  }
  return markers;
}

// The ground the map is orthorectified onto, and the seams' tie points.
json GroundJson(const imaging::MosaicReport& r) {
  return {{"model", r.ground.used ? "surface" : "plane"},
          {"reason", r.ground.reason},
          {"file", r.ground.surface.empty() ? json(nullptr) : json("dsm.tif")},
          {"tie_points", r.ground.points},
          {"spacing_m", Round(r.ground.surface.spacing_m, 2)},
          {"relief_m", Round(r.ground.relief_m, 3)},
          {"plane_rms_px", Round(r.ground.plane_rms_px, 3)},
          {"surface_rms_px", Round(r.ground.surface_rms_px, 3)},
          {"seam_tie_points",
           {{"tried", r.seam_ties.tried},
            {"added", r.seam_ties.added},
            {"adjusted_rms_px", Round(r.seam_ties.adjusted_rms_px, 3)}}}};
}

// The accuracy against the markers, when there are any.
void AddMarkers(const imaging::MosaicReport& r, json* j) {
  if (!r.has_markers) return;
  const imaging::MosaicQuality& q = r.quality;
  const double gsd = r.ortho.gsd_m > 0 ? r.ortho.gsd_m : 1.0;
  json& o = *j;
  o["checkpoints"] = StatsJson(q.checkpoints_m, 4);
  o["checkpoints"]["rms_gsd"] = Round(q.checkpoints_m.rms / gsd, 2);
  o["control"] = StatsJson(q.control_m, 4);
  o["control"]["rms_gsd"] = Round(q.control_m.rms / gsd, 2);
  o["expected_gps_only_rms_m"] = Round(r.expected_gps_only_m, 3);
  o["markers"] = MarkersJson(q);
}

}  // namespace

json MosaicSummary(const imaging::MosaicReport& r) {
  const imaging::BundleResult& b = r.bundle;
  const imaging::OrthoResult& o = r.ortho;
  const imaging::MosaicQuality& q = r.quality;
  json j = {
      {"photos_input", r.photos_input},
      {"photos_usable", static_cast<int>(r.photos.photos.size())},
      {"photos_registered", b.registered},
      {"photos_left_out", b.left_out},
      {"photos_not_in_map", NotInMap(r.not_in_map)},
      {"altitude_drift_m", Round(b.altitude_drift_m, 2)},
      {"vignetting_corner", VignettingCorners(o)},
      {"seam_brightness_step_dn", Round(o.seam_step_dn, 2)},
      {"seam_visibility",
       {{"ratio", Round(o.seam_visibility.Ratio(), 3)},
        {"seam_step_dn", Round(o.seam_visibility.SeamStepDn(), 3)},
        {"control_step_dn", Round(o.seam_visibility.ControlStepDn(), 3)},
        {"crossings", o.seam_visibility.seam_steps},
        {"controls", o.seam_visibility.control_steps},
        {"disagreeing_share", Round(o.seam_visibility.DisagreeingShare(), 4)},
        {"seam_length_m", Round(o.seam_visibility.seam_pixels * o.gsd_m, 1)},
        {"disagreeing_length_m", Round(o.seam_visibility.disagreeing_pixels * o.gsd_m, 1)}}},
      {"seam_finder",
       {{"model", o.seam_finder.model},
        {"nodes", o.seam_finder.nodes},
        {"moved_nodes", o.seam_finder.moved_nodes},
        {"energy_nadir", Round(o.seam_finder.energy_nadir, 0)},
        {"energy", Round(o.seam_finder.energy, 0)}}},
      {"vegetation_index",
       {{"file", "vegetation.tif"}, {"index", r.vegetation.index}, {"formula", r.vegetation.formula},
        {"gsd_m", Round(r.vegetation.gsd_m, 4)},
        {"p2", Round(r.vegetation.p2, 2)}, {"p50", Round(r.vegetation.p50, 2)},
        {"p98", Round(r.vegetation.p98, 2)}}},
      {"photos_in_map", o.photos_used},
      {"components", b.components},
      {"largest_component", b.largest_component},
      {"features", r.features},
      {"features_reason", r.detector_reason},
      {"pyramid_levels", r.pyramid_levels},
      {"pyramid_reason", r.pyramid_reason},
      {"pairs_candidate", r.pairs_candidate},
      {"pairs_matched", b.pairs_matched},
      {"pairs_refitted_geotag", b.pairs_refitted},
      {"pairs_rejected_geotag", b.pairs_rejected_geotag},
      {"pairs_rejected_loops", b.pairs_rejected_loops},
      {"pairs_rejected_bundle", b.pairs_rejected_bundle},
      {"pairs_used", b.pairs_used},
      {"tracks", b.tracks},
      {"observations", b.observations},
      {"reprojection_rms_px", Round(b.reprojection_rms_px, 3)},
      {"tie_point_heights",
       {{"model", b.free_heights ? "free" : "plane"},
        {"plane_sigma_px", Round(b.plane_sigma_px, 3)},
        {"free_sigma_px", Round(b.free_heights_sigma_px, 3)}}},
      {"gps_residual_rms_m", Round(b.gps_residual_rms_m, 3)},
      {"gps_vertical_rms_m", Round(b.gps_vertical_rms_m, 3)},
      {"gcp_observations", b.gcp_observations},
      {"gcp_rms_px", Round(b.gcp_rms_px, 3)},
      {"ground_altitude_m", Round(b.ground_z_m, 3)},
      {"bundle_iterations", b.iterations},
      {"ground", GroundJson(r)},
      {"gsd_m", Round(o.gsd_m, 5)},
      {"width_px", o.width_px},
      {"height_px", o.height_px},
      {"epsg", r.photos.frame.epsg()},
      {"coverage_pct", Round(o.coverage_pct, 2)},
      {"seam_misalignment_px", StatsJson(q.seams_px, 3)},
      {"seam_samples", q.seam_samples},
      {"seam_misalignment_within_groups_px", StatsJson(q.seams_within_groups_px, 3)},
      {"warnings", r.warnings}};
  AddMarkers(r, &j);
  return j;
}

nlohmann::json MosaicTimingJson(const imaging::MosaicTiming& t) {
  return {{"load_s", Round(t.load_s, 3)},
          {"features_s", Round(t.features_s, 3)},
          {"matching_s", Round(t.matching_s, 3)},
          {"bundle_s", Round(t.bundle_s, 3)},
          {"ground_s", Round(t.ground_s, 3)},
          {"seam_ties_s", Round(t.seam_ties_s, 3)},
          {"compose_s", Round(t.compose_s, 3)},
          {"cog_s", Round(t.cog_s, 3)},
          {"vegetation_s", Round(t.vegetation_s, 3)},
          {"quality_s", Round(t.quality_s, 3)},
          {"total_s", Round(t.total_s, 3)},
          {"photo_decode_s", Round(t.photo_decode_s, 3)},
          {"photo_decodes", t.photo_decodes},
          {"peak_cache_mb", Round(t.peak_cache_bytes / 1048576.0, 1)},
          {"peak_mb_after",
           {{"features", Round(t.features_peak_mb, 1)},
            {"matching", Round(t.matching_peak_mb, 1)},
            {"bundle", Round(t.bundle_peak_mb, 1)},
            {"ground", Round(t.ground_peak_mb, 1)},
            {"map", Round(t.map_peak_mb, 1)}}}};
}

}  // namespace fleetmap::reports
