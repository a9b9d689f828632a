#include "imaging/mosaic/bundle/initial_poses.h"

#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <tuple>

#include "core/text_format.h"
#include "imaging/camera_model.h"
#include "imaging/mosaic/bundle/flight_heights.h"
#include "imaging/mosaic/features/homography.h"
#include "imaging/mosaic/median.h"

namespace fleetmap::imaging::bundle {

namespace {

constexpr double kMaxGimbalTiltDeg = 20.0;  // from nadir: an oblique photo beyond

Eigen::Vector3d AngleAxisFor(const Eigen::Vector3d& center, double yaw_enu, double pitch_rad) {
  const CameraPose pose = NadirCameraPose(center, Eigen::Vector3d(0, pitch_rad, yaw_enu));
  const Eigen::Matrix3d r = pose.world_from_camera.transpose();
  Eigen::Vector3d aa;
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(r.data()), aa.data());
  return aa;
}

double CircularMean(const std::vector<std::pair<double, double>>& angle_weight) {
  double sx = 0, sy = 0;
  for (auto [a, w] : angle_weight) {
    sx += w * std::cos(a);
    sy += w * std::sin(a);
  }
  return std::atan2(sy, sx);
}

// The rotation of a pair's homography: yaw_b - yaw_a.
double PairRotation(const PhotoPair& pr) {
  const cv::Matx33d& h = pr.a_to_b;
  return std::atan2(h(1, 0) - h(0, 1), h(0, 0) + h(1, 1));
}

// Headings (ENU yaw) of the photos: from the tags when they have one
// otherwise first from the pairs' image motion against their GPS baselines
// (`votes`), then refined by rotation averaging: yaw_b = yaw_a + the
// rotation of the pair's homography, estimates more than 20 degrees from
// the consensus ignored. A photo with nothing to go on takes the fleet's
// mean heading.
std::vector<double> InitialYaws(const PhotoSet& set, const std::vector<PhotoPair>& pairs,
                                const std::vector<std::vector<std::pair<double, double>>>& votes) {
  const int n = static_cast<int>(set.photos.size());
  std::vector<double> yaw(n, 0.0);
  std::vector<char> known(n, 0);
  std::vector<std::pair<double, double>> all;
  for (int i = 0; i < n; ++i) {
    const Photo& p = set.photos[i];
    if (p.has_heading) {
      yaw[i] = (90.0 - p.heading_deg) * std::numbers::pi / 180.0;
      known[i] = 1;
    } else if (!votes[i].empty()) {
      yaw[i] = CircularMean(votes[i]);
    }
    if (p.has_heading || !votes[i].empty()) all.push_back({yaw[i], 1.0});
  }
  TurnContradictedHeadings(votes, known, &yaw);
  const double fleet = all.empty() ? 0.0 : CircularMean(all);
  for (int i = 0; i < n; ++i) {
    if (!known[i] && votes[i].empty()) yaw[i] = fleet;
  }
  for (int iteration = 0; iteration < 5; ++iteration) {
    std::vector<std::vector<std::pair<double, double>>> est(n);
    for (const PhotoPair& pr : pairs) {
      const double phi = PairRotation(pr);
      const double w = static_cast<double>(pr.matches.size());
      est[pr.b].push_back({yaw[pr.a] + phi, w});
      est[pr.a].push_back({yaw[pr.b] - phi, w});
    }
    std::vector<double> next = yaw;
    for (int i = 0; i < n; ++i) {
      if (known[i] || est[i].empty()) continue;
      for (auto [a, w] : votes[i]) est[i].push_back({a, w});
      const double mean = CircularMean(est[i]);
      std::vector<std::pair<double, double>> close;
      for (auto [a, w] : est[i]) {
        if (std::fabs(std::remainder(a - mean, 2 * std::numbers::pi)) < 20.0 * std::numbers::pi / 180.0) close.push_back({a, w});
      }
      next[i] = close.empty() ? mean : CircularMean(close);
    }
    yaw = next;
  }
  return yaw;
}

}  // namespace

// Step 1: one set of intrinsics per camera key, every camera at its geotag.
void StartCameras(const PhotoSet& set, BundleResult* b) {
  std::map<std::string, int> key_index;
  b->cameras.resize(set.photos.size());
  for (size_t i = 0; i < set.photos.size(); ++i) {
    const Photo& p = set.photos[i];
    auto [it, added] = key_index.try_emplace(p.camera_key, static_cast<int>(b->intrinsics.size()));
    if (added) {
      Intrinsics in;
      in.key = p.camera_key;
      in.f = p.focal_px;
      in.aspect = p.aspect;
      in.cx = p.width_px / 2.0;
      in.cy = p.height_px / 2.0;
      in.width = p.width_px;
      in.height = p.height_px;
      b->intrinsics.push_back(in);
    }
    b->cameras[i].intrinsics = it->second;
    b->cameras[i].center = p.gps;
  }
}

PairVotes VotesFromPairs(const PhotoSet& set, const std::vector<PhotoPair>& pairs) {
  PairVotes v;
  v.heights.resize(set.photos.size());
  v.yaw.resize(set.photos.size());
  for (const PhotoPair& pr : pairs) {
    const Photo& pa = set.photos[pr.a];
    const Photo& pb = set.photos[pr.b];
    const Eigen::Vector2d d = pb.gps.head<2>() - pa.gps.head<2>();
    const cv::Point2d ca(pa.width_px / 2.0, pa.height_px / 2.0);
    const cv::Point2d hc = Apply(pr.a_to_b, ca);
    const cv::Point2d D = ca - hc;  // b's displacement, in b's pixels
    const double shift = std::hypot(D.x, D.y);
    if (d.norm() < 4.0 || shift < 20.0) continue;
    const double scale = std::fabs(LocalScale(pr.a_to_b, ca));  // gsd_a / gsd_b
    const double gsd_b = d.norm() / shift;
    const double gsd_a = gsd_b * scale;
    v.heights[pr.b].push_back(gsd_b * pb.focal_px);
    v.heights[pr.a].push_back(gsd_a * pa.focal_px);
    v.grounds.push_back(pb.gps.z() - gsd_b * pb.focal_px);
    v.grounds.push_back(pa.gps.z() - gsd_a * pa.focal_px);
    // Heading votes: the world angle of d against its angle in b's image.
    const double world_angle = std::atan2(d.y(), d.x());
    const double image_angle = std::atan2(-D.y, D.x);
    v.yaw[pr.b].push_back({world_angle - image_angle + std::numbers::pi / 2, d.norm()});
    // And in a's image: a's displacement seen from b, mapped back.
    const cv::Point2d cb(pb.width_px / 2.0, pb.height_px / 2.0);
    const cv::Point2d ha = Apply(pr.a_to_b.inv(), cb);
    const cv::Point2d Da = cb - ha;
    v.yaw[pr.a].push_back({world_angle + std::numbers::pi - std::atan2(-Da.y, Da.x) + std::numbers::pi / 2, d.norm()});
  }
  return v;
}

// Step 3: the ground, each camera's height and attitude. The heights come
// from the image scale wherever the altitudes disagree with it by more
// than their stated accuracy (consumer altitudes drift), and photos taken
// far from the survey's height or pointed obliquely are left out
// (`left_out[i]` non-empty, the reason).
std::vector<std::string> PlaceCameras(const PhotoSet& set, const std::vector<PhotoPair>& pairs,
                                      const PairVotes& votes, const MosaicOptions& o,
                                      bool survey_photos_only, BundleResult* b) {
  const int n = static_cast<int>(set.photos.size());
  std::vector<HeightClues> clues(n);
  for (int i = 0; i < n; ++i) {
    const Photo& p = set.photos[i];
    clues[i] = {p.has_altitude, p.gps.z(), p.has_relative_altitude, p.relative_altitude_m,
                votes.heights[i]};
  }
  FlightHeights h = EstimateHeights(clues, CaptureOrder(set));
  if (survey_photos_only) {
    // fleetmap's own photos: every one on a survey leg, the altitudes as
    // measured, whatever the layers of a fleet make of a running median
    // (belmonte_small's 40 and 50 m layers, interleaved in time, "drift"
    // by 10.5 m).
    h.left_out.assign(n, "");
    h.altitude_drift_m = 0.0;
  }
  std::vector<std::string> left_out = h.left_out;
  bool all_altitudes = true;
  for (const Photo& p : set.photos) all_altitudes = all_altitudes && p.has_altitude;
  b->altitude_drift_m = h.altitude_drift_m;
  for (int i = 0; i < n; ++i) b->cameras[i].altitude_prior_m = set.photos[i].gps.z();
  const bool trust_altitudes = all_altitudes && h.altitude_drift_m <= 3.0 * o.gps_vertical_sigma_m;
  if (!h.known) {
    double alt = 0;
    for (const Photo& p : set.photos) alt += p.gps.z() / n;
    b->ground_z_m = alt - 30.0;
    b->warnings.push_back("no pair gave the ground height; assumed 30 m below the photos");
  } else if (trust_altitudes) {
    b->ground_z_m = Median(votes.grounds);
  } else {
    // The altitudes drift or are missing: heights from the image scale,
    // and the altitudes, less their drift, as the prior.
    b->ground_z_m = h.ground_z_m;
    for (int i = 0; i < n; ++i) {
      b->cameras[i].altitude_prior_m = set.photos[i].gps.z() - h.drift_m[i];
      if (left_out[i].empty()) b->cameras[i].center.z() = h.ground_z_m + h.height_m[i];
    }
    if (all_altitudes) {
      b->warnings.push_back("the geotags' altitudes drift by " + Fixed(h.altitude_drift_m, 1) +
                            " m over the flight: the cameras' heights are solved from the image "
                            "scale, with the altitudes less their drift as the prior");
    }
  }
  const std::vector<double> yaw = InitialYaws(set, pairs, votes.yaw);
  for (int i = 0; i < n; ++i) {
    const Photo& p = set.photos[i];
    const double tilt = p.pitch_deg + 90.0;
    if (p.has_attitude && std::fabs(tilt) > kMaxGimbalTiltDeg && left_out[i].empty()) {
      left_out[i] = "an oblique photo (gimbal pitch " + Fixed(p.pitch_deg, 1) + " degrees; -90 is "
                    "straight down)";
    }
    if (b->cameras[i].center.z() - b->ground_z_m < 1.0 && left_out[i].empty()) {
      left_out[i] = "its altitude " + Fixed(p.gps.z(), 1) + " m is not above the ground (" +
                    Fixed(b->ground_z_m, 1) + " m) found from the photos";
    }
    // The gimbal's tilt, where the drone wrote it, starts the attitude:
    // an aircraft pitched up by `tilt` looks that far ahead of nadir.
    const double pitch_rad = p.has_attitude ? -tilt * std::numbers::pi / 180.0 : 0.0;
    b->cameras[i].angle_axis = AngleAxisFor(b->cameras[i].center, yaw[i], pitch_rad);
  }
  return left_out;
}

int TurnContradictedHeadings(const std::vector<std::vector<std::pair<double, double>>>& votes,
                             const std::vector<char>& known, std::vector<double>* yaw) {
  int turned = 0;
  for (size_t i = 0; i < yaw->size(); ++i) {
    if (!known[i] || votes[i].empty()) continue;
    const double off = std::remainder(CircularMean(votes[i]) - (*yaw)[i], 2 * std::numbers::pi);
    if (std::fabs(off) <= std::numbers::pi / 2) continue;
    (*yaw)[i] += std::numbers::pi;
    ++turned;
  }
  return turned;
}

}  // namespace fleetmap::imaging::bundle
