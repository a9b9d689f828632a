#include "imaging/mosaic/bundle/bundle_adjust.h"

#include <ceres/rotation.h>

#include <cmath>
#include <map>

#include "core/union_find.h"
#include "imaging/mosaic/bundle/initial_poses.h"
#include "imaging/mosaic/bundle/pair_checks.h"
#include "imaging/mosaic/bundle/solver.h"
#include "imaging/mosaic/bundle/tracks.h"
#include "imaging/mosaic/projection.h"

namespace fleetmap::imaging {

using bundle::BuildTracks;
using bundle::CheckAgainstGeotags;
using bundle::FreeTheHeights;
using bundle::KeepTiePoints;
using bundle::kPairErrorPx;
using bundle::PairMedianError;
using bundle::PairVotes;
using bundle::PlaceCameras;
using bundle::SizeFactor;
using bundle::Solve;
using bundle::StartCameras;
using bundle::Track;
using bundle::VotesFromPairs;

cv::Point2d ProjectPixel(const BundleResult& b, int c, const Eigen::Vector3d& world, bool* ok) {
  const CameraEstimate& cam = b.cameras[c];
  const Intrinsics& in = b.intrinsics[cam.intrinsics];
  const double intr[3] = {in.f, in.k1, in.k2};
  double px[2];
  *ok = ProjectToPixel(cam.angle_axis.data(), cam.center.data(), intr, in.aspect, in.cx, in.cy,
                       world.data(), px);
  return {px[0], px[1]};
}

bool ProjectGround(const BundleResult& b, int c, double x, double y, double* u, double* v) {
  return ProjectPoint(b, c, Eigen::Vector3d(x, y, b.ground_z_m), u, v);
}

bool ProjectPoint(const BundleResult& b, int c, const Eigen::Vector3d& world, double* u,
                  double* v) {
  const CameraEstimate& cam = b.cameras[c];
  const Intrinsics& in = b.intrinsics[cam.intrinsics];
  const double intr[3] = {in.f, in.k1, in.k2};
  double px[2];
  if (!ProjectToPixel(cam.angle_axis.data(), cam.center.data(), intr, in.aspect, in.cx, in.cy,
                      world.data(), px)) {
    return false;
  }
  *u = px[0];
  *v = px[1];
  return true;
}

Eigen::Vector2d BackProject(const BundleResult& b, int c, double u, double v) {
  const CameraEstimate& cam = b.cameras[c];
  const Intrinsics& in = b.intrinsics[cam.intrinsics];
  const double xd = (u - in.cx) / in.f, yd = (v - in.cy) / (in.f * in.aspect);
  double x = xd, y = yd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double f = 1 + in.k1 * r2 + in.k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  const double ray_c[3] = {x, y, 1.0};
  const double minus[3] = {-cam.angle_axis.x(), -cam.angle_axis.y(), -cam.angle_axis.z()};
  double ray_w[3];
  ceres::AngleAxisRotatePoint(minus, ray_c, ray_w);
  if (ray_w[2] > -1e-9) return {NAN, NAN};
  const double t = (b.ground_z_m - cam.center.z()) / ray_w[2];
  return {cam.center.x() + t * ray_w[0], cam.center.y() + t * ray_w[1]};
}

namespace {

constexpr int kMinObservations = 15;  // to count a photo as registered

// Step 8: the connected groups of registered photos over the pairs the
// adjustment kept, and a warning for each group outside the largest. After
// the adjustment, not before: a photo tied by pairs but with too few tie
// points is in no group (Seneca's largest group read 162 photos with 161
// registered), and a pair the adjusted block dropped ties nothing.
void CountComponents(const PhotoSet& set, const std::vector<PhotoPair>& pairs, BundleResult* b) {
  const int n = static_cast<int>(set.photos.size());
  UnionFind uf(n);
  for (const PhotoPair& pr : pairs) uf.Join(pr.a, pr.b);
  std::map<int, int> size;
  for (int i = 0; i < n; ++i) {
    if (b->cameras[i].registered) ++size[uf.Find(i)];
  }
  b->components = static_cast<int>(size.size());
  b->component.resize(n);
  for (int i = 0; i < n; ++i) b->component[i] = uf.Find(i);
  int largest_root = -1;
  for (auto [root, s] : size) {
    if (s > b->largest_component) {
      b->largest_component = s;
      largest_root = root;
      b->largest_group = root;
    }
  }
  std::map<int, std::vector<std::string>> others;
  for (int i = 0; i < n; ++i) {
    if (uf.Find(i) != largest_root && b->cameras[i].registered) {
      others[uf.Find(i)].push_back(set.photos[i].name);
    }
  }
  for (const auto& [root, names] : others) {
    // A group of one is not named here: a photo with too few tie points
    // is not registered, and Summarize names it.
    if (names.size() < 2) continue;
    std::string list;
    for (size_t k = 0; k < names.size() && k < 6; ++k) list += (k ? ", " : "") + names[k];
    if (names.size() > 6) list += ", ...";
    b->warnings.push_back("a group of " + std::to_string(names.size()) +
                          " photo(s) matches none of the main block (" + list +
                          "); it is placed by its geotags alone, and only where the block's photos do not see");
  }
}

// Step 5: adjust, then drop the pairs the adjusted block disagrees with
// (their median transfer error is large: a wrong homography that fooled
// the checks above) and adjust again, from the poses just adjusted (the
// Huber loss kept the wrong pairs from pulling them far; on Seneca, which
// drops 50 pairs, starting again from the geotags took 129 iterations).
std::vector<Track> AdjustRounds(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
                                const MosaicOptions& o, std::vector<PhotoPair>* pairs,
                                BundleResult* result) {
  BundleResult& b = *result;
  const int n = static_cast<int>(set.photos.size());
  std::vector<std::array<double, 3>> intr(b.intrinsics.size());
  for (size_t k = 0; k < b.intrinsics.size(); ++k) intr[k] = {b.intrinsics[k].f, 0.0, 0.0};
  std::vector<Track> tracks;
  BundleResult view;  // the block as adjusted, with its adjusted intrinsics
  for (int round = 0; round < 3; ++round) {
    tracks = BuildTracks(*pairs, features, round == 0 ? b : view, n);
    Solve(set, features, o, false, &tracks, &intr, &b);
    view = b;
    for (size_t k = 0; k < intr.size(); ++k) {
      view.intrinsics[k].f = intr[k][0];
      view.intrinsics[k].k1 = intr[k][1];
      view.intrinsics[k].k2 = intr[k][2];
    }
    std::vector<PhotoPair> agreeing;
    for (PhotoPair& pr : *pairs) {
      const Photo& pb = set.photos[pr.b];
      const double allowed = kPairErrorPx * SizeFactor(pb);
      if (PairMedianError(pr, features, view) <= allowed) agreeing.push_back(std::move(pr));
    }
    const int dropped = static_cast<int>(pairs->size() - agreeing.size());
    *pairs = std::move(agreeing);
    b.pairs_rejected_bundle += dropped;
    if (dropped == 0) break;
  }
  FreeTheHeights(set, features, o, &tracks, &intr, &b);
  for (size_t k = 0; k < intr.size(); ++k) b.intrinsics[k].f = intr[k][0];
  return tracks;
}

// Step 6: which photos are registered, and the residuals.
void Summarize(const PhotoSet& set, const MosaicOptions& o, const std::vector<std::string>& left_out,
               BundleResult* result) {
  BundleResult& b = *result;
  const int n = static_cast<int>(set.photos.size());
  double gh = 0, gv = 0;
  int with_altitude = 0;
  for (int i = 0; i < n; ++i) {
    CameraEstimate& c = b.cameras[i];
    c.registered = c.observations >= kMinObservations && left_out[i].empty();
    b.registered += c.registered ? 1 : 0;
    gh += (c.center.head<2>() - set.photos[i].gps.head<2>()).squaredNorm();
    if (set.photos[i].has_altitude) {
      gv += std::pow(c.center.z() - set.photos[i].gps.z(), 2);
      ++with_altitude;
    }
  }
  b.gps_residual_rms_m = std::sqrt(gh / n);
  b.gps_vertical_rms_m = with_altitude ? std::sqrt(gv / with_altitude) : 0.0;
  if (o.use_gcps && !set.gcps.empty()) {
    double sq = 0;
    for (const GcpObservation& g : set.gcps) {
      bool ok = false;
      const cv::Point2d px = ProjectPixel(b, g.photo, g.world, &ok);
      sq += std::pow(px.x - g.u_px, 2) + std::pow(px.y - g.v_px, 2);
    }
    b.gcp_rms_px = std::sqrt(sq / set.gcps.size());
  }
  for (int i = 0; i < n; ++i) {
    std::string why = left_out[i];
    if (!why.empty()) {
      ++b.left_out;
      b.cameras[i].left_out = true;
    } else if (!b.cameras[i].registered) {
      why = "matches too few others (" + std::to_string(b.cameras[i].observations) +
            " tie points)";
    }
    if (why.empty()) continue;
    b.not_mapped.push_back({set.photos[i].name, why});
    b.warnings.push_back(set.photos[i].name + ": " + why + "; left out of the map");
  }
}

}  // namespace

BundleResult AdjustBundle(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
                          std::vector<PhotoPair> pairs, const MosaicOptions& o,
                          bool survey_photos_only) {
  BundleResult b;
  b.pairs_matched = static_cast<int>(pairs.size());
  StartCameras(set, &b);
  const PairVotes votes = VotesFromPairs(set, pairs);
  const std::vector<std::string> left_out =
      PlaceCameras(set, pairs, votes, o, survey_photos_only, &b);
  std::vector<PhotoPair> kept;
  for (PhotoPair& pr : pairs) {
    if (left_out[pr.a].empty() && left_out[pr.b].empty()) kept.push_back(std::move(pr));
  }
  pairs = CheckAgainstGeotags(set, features, o, std::move(kept), &b);
  const std::vector<Track> tracks = AdjustRounds(set, features, o, &pairs, &b);
  b.pairs_used = static_cast<int>(pairs.size());
  b.tracks = static_cast<int>(tracks.size());
  Summarize(set, o, left_out, &b);
  KeepTiePoints(features, tracks, &b);
  CountComponents(set, pairs, &b);
  return b;
}

double AdjustOverTiePoints(const PhotoSet& set, const MosaicOptions& o, BundleResult* result) {
  BundleResult& b = *result;
  // Each tie point's views as features of their photos, where Solve reads
  // the observations.
  std::vector<PhotoFeatures> views(set.photos.size());
  std::vector<Track> tracks(b.tie_points.size());
  for (size_t k = 0; k < b.tie_points.size(); ++k) {
    const TiePoint& tp = b.tie_points[k];
    Track& t = tracks[k];
    for (const auto& [p, px] : tp.seen) {
      t.obs.emplace_back(p, static_cast<int>(views[p].points.size()));
      views[p].points.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
    }
    t.xyz[0] = tp.xy.x();
    t.xyz[1] = tp.xy.y();
    t.xyz[2] = b.free_heights ? tp.z_m - b.ground_z_m : 0.0;
  }
  std::vector<std::array<double, 3>> intr;
  for (const Intrinsics& in : b.intrinsics) intr.push_back({in.f, in.k1, in.k2});
  // What AdjustBundle reported is of the features' tracks: kept.
  std::vector<int> observations;
  for (const CameraEstimate& c : b.cameras) observations.push_back(c.observations);
  const double rms = b.reprojection_rms_px, sigma = b.reprojection_sigma_px;
  const int count = b.observations, gcps = b.gcp_observations, iterations = b.iterations;
  Solve(set, views, o, b.free_heights, &tracks, &intr, &b);
  const double adjusted_rms = b.reprojection_rms_px;
  for (size_t k = 0; k < intr.size(); ++k) b.intrinsics[k].f = intr[k][0];
  for (size_t k = 0; k < tracks.size(); ++k) {
    TiePoint& tp = b.tie_points[k];
    tp.xy = Eigen::Vector2d(tracks[k].xyz[0], tracks[k].xyz[1]);
    tp.z_m = b.ground_z_m + tracks[k].xyz[2];
  }
  for (size_t i = 0; i < b.cameras.size(); ++i) b.cameras[i].observations = observations[i];
  b.reprojection_rms_px = rms;
  b.reprojection_sigma_px = sigma;
  b.observations = count;
  b.gcp_observations = gcps;
  b.iterations = iterations;
  return adjusted_rms;
}

}  // namespace fleetmap::imaging
