#include "imaging/mosaic/bundle/bundle_adjust.h"

#include <algorithm>
#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <tuple>
#include <opencv2/core.hpp>

#include "imaging/camera_model.h"
#include "imaging/mosaic/bundle/flight_heights.h"
#include "imaging/mosaic/grid_cell.h"
#include "imaging/mosaic/features/homography.h"
#include "imaging/mosaic/median.h"
#include "imaging/mosaic/projection.h"
#include "core/process_memory.h"
#include "core/union_find.h"
#include "core/error.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxMatchesPerPair = 100;
// Matches the bundle takes in all: past kMatchBudget / kMaxMatchesPerPair
// pairs (15 000: about 3 000 photos) each pair gives fewer, down to
// kMinMatchesPerPair, so that memory stays under 4 GB at 10 000 photos
// (3.7 million observations took 4.7 GB in the solver).
constexpr long kMatchBudget = 1'500'000;
constexpr int kMinMatchesPerPair = 30;
int MatchesPerPair(size_t pairs) {
  if (pairs == 0) return kMaxMatchesPerPair;
  const long share = kMatchBudget / static_cast<long>(pairs);
  return static_cast<int>(std::clamp<long>(share, kMinMatchesPerPair, kMaxMatchesPerPair));
}
constexpr int kMinObservations = 15;  // to count a photo as registered
constexpr double kTiltSigmaRad = 0.2;
constexpr double kFocalSigma = 0.05;  // relative prior on the focal length
// How far a tie point's height may stray from the common plane before its
// prior weighs as much as one pixel of reprojection: only the gauge (the
// plane and the mean of the heights are one unknown); the photos' parallax
// decides each height.
constexpr double kPointHeightSigmaM = 2.0;
// The adjustment with the heights free is kept when its reprojection error
// per degree of freedom is at most this fraction of the plane's: over a
// flat field the two differ only by the points' noise, and the plane is
// the better model.
constexpr double kFreeHeightsBetter = 0.9;
// A pair's median transfer error over the adjusted block's ground plane
// beyond this, in photos of kReferenceDiagonalPx and in proportion in
// larger ones, is a wrong pair: relief, trees and houses off the plane
// shift a right pair's points by a share of the photo's size, not by a
// fixed number of pixels (Seneca's 3600 x 2700 px photos lost 26 pairs at
// a flat 3 px and the adjustment ran three rounds; in proportion, none
// and one round, with the same photos registered).
constexpr double kPairErrorPx = 3.0;
// A loop of three homographies closes within this, in photos of
// kReferenceDiagonalPx (1280 x 960), and in proportion in larger ones
// (a homography misses lens distortion by more pixels there); a repeated
// vine row is several times farther.
constexpr double kLoopErrorPx = 12.0;
constexpr double kReferenceDiagonalPx = 1600.0;

// How many times a photo's diagonal is kReferenceDiagonalPx's, at least 1:
// what the pixel limits above grow by.
double SizeFactor(const Photo& p) {
  return std::max(1.0, std::hypot(p.width_px, p.height_px) / kReferenceDiagonalPx);
}

// A tie point's observation; its ground point on the plane, or with
// `kFreeHeight` its height above the plane too (p[2]).
template <bool kFreeHeight>
struct ReprojectionError {
  ReprojectionError(double u, double v, double aspect, double cx, double cy)
      : u(u), v(v), aspect(aspect), cx(cx), cy(cy) {}
  template <typename T>
  bool operator()(const T* aa, const T* c, const T* intr, const T* z, const T* p, T* r) const {
    const T world[3] = {p[0], p[1], kFreeHeight ? z[0] + p[2] : z[0]};
    T px[2];
    if (!ProjectToPixel(aa, c, intr, aspect, cx, cy, world, px)) return false;
    r[0] = px[0] - T(u);
    r[1] = px[1] - T(v);
    return true;
  }
  double u, v, aspect, cx, cy;
};

struct GcpError {
  GcpError(const GcpObservation& o, double aspect, double cx, double cy)
      : o(o), aspect(aspect), cx(cx), cy(cy) {}
  template <typename T>
  bool operator()(const T* aa, const T* c, const T* intr, T* r) const {
    const T world[3] = {T(o.world.x()), T(o.world.y()), T(o.world.z())};
    T px[2];
    if (!ProjectToPixel(aa, c, intr, aspect, cx, cy, world, px)) return false;
    r[0] = px[0] - T(o.u_px);
    r[1] = px[1] - T(o.v_px);
    return true;
  }
  GcpObservation o;
  double aspect, cx, cy;
};

struct GpsPrior {
  GpsPrior(const Eigen::Vector3d& gps, double sh, double sv) : gps(gps), sh(sh), sv(sv) {}
  template <typename T>
  bool operator()(const T* c, T* r) const {
    r[0] = (c[0] - T(gps.x())) / T(sh);
    r[1] = (c[1] - T(gps.y())) / T(sh);
    r[2] = sv > 0 ? (c[2] - T(gps.z())) / T(sv) : T(0);  // sv 0: no altitude
    return true;
  }
  Eigen::Vector3d gps;
  double sh, sv;
};

// The optical axis points roughly down: the world x, y of the camera's z
// axis are small.
struct TiltPrior {
  template <typename T>
  bool operator()(const T* aa, T* r) const {
    const T minus[3] = {-aa[0], -aa[1], -aa[2]};  // camera -> world
    const T z[3] = {T(0), T(0), T(1)};
    T w[3];
    ceres::AngleAxisRotatePoint(minus, z, w);
    r[0] = w[0] / T(kTiltSigmaRad);
    r[1] = w[1] / T(kTiltSigmaRad);
    return true;
  }
};

struct PointHeightPrior {
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = p[2] / T(kPointHeightSigmaM);
    return true;
  }
};

struct FocalPrior {
  explicit FocalPrior(double f0) : f0(f0) {}
  template <typename T>
  bool operator()(const T* intr, T* r) const {
    r[0] = (intr[0] - T(f0)) / T(kFocalSigma * f0);
    return true;
  }
  double f0;
};

Eigen::Vector3d AngleAxisFor(const Eigen::Vector3d& center, double yaw_enu, double pitch_rad) {
  const CameraPose pose = NadirCameraPose(center, Eigen::Vector3d(0, pitch_rad, yaw_enu));
  const Eigen::Matrix3d r = pose.world_from_camera.transpose();
  Eigen::Vector3d aa;
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(r.data()), aa.data());
  return aa;
}

cv::Point2d ProjectD(const BundleResult& b, int c, const Eigen::Vector3d& world, bool* ok) {
  const CameraEstimate& cam = b.cameras[c];
  const Intrinsics& in = b.intrinsics[cam.intrinsics];
  const double intr[3] = {in.f, in.k1, in.k2};
  double px[2];
  *ok = ProjectToPixel(cam.angle_axis.data(), cam.center.data(), intr, in.aspect, in.cx, in.cy,
                       world.data(), px);
  return {px[0], px[1]};
}

// Loop consistency: for photos a, b, c with all three pairs, a's points
// carried to c through b must land where the direct homography puts them.
// A wrong pair (repeated rows fool RANSAC too) breaks every loop it is in;
// a pair in more broken loops than closed ones is dropped.
std::vector<PhotoPair> DropInconsistentLoops(std::vector<PhotoPair> pairs,
                                             const std::vector<PhotoFeatures>& features,
                                             const PhotoSet& set, int* dropped) {
  std::map<std::pair<int, int>, int> index;
  std::map<int, std::vector<int>> neighbours;
  for (size_t k = 0; k < pairs.size(); ++k) {
    index[{pairs[k].a, pairs[k].b}] = static_cast<int>(k);
    neighbours[pairs[k].a].push_back(pairs[k].b);
    neighbours[pairs[k].b].push_back(pairs[k].a);
  }
  auto h = [&](int i, int j) {
    const auto it = index.find({std::min(i, j), std::max(i, j)});
    const cv::Matx33d& m = pairs[it->second].a_to_b;
    return i < j ? m : m.inv();
  };
  std::vector<int> good(pairs.size(), 0), bad(pairs.size(), 0);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const int a = pairs[k].a, b = pairs[k].b;
    for (int c : neighbours[a]) {
      if (c == b || !index.count({std::min(b, c), std::max(b, c)})) continue;
      if (c < b) continue;  // each loop once per pair
      const cv::Matx33d ab = h(a, b), bc = h(b, c), ac = h(a, c);
      // a's points that the direct pair matched and that b sees too.
      const PhotoPair& direct = pairs[index[{std::min(a, c), std::max(a, c)}]];
      const Photo& pb = set.photos[b];
      double worst = -1;
      const int step = std::max<int>(1, static_cast<int>(direct.matches.size()) / 12);
      for (size_t m = 0; m < direct.matches.size(); m += step) {
        const cv::Point2f q = a < c ? features[a].points[direct.matches[m].first]
                                    : features[a].points[direct.matches[m].second];
        const cv::Point2d p(q.x, q.y);
        const cv::Point2d in_b = Apply(ab, p);
        if (in_b.x < 0 || in_b.y < 0 || in_b.x > pb.width_px || in_b.y > pb.height_px) continue;
        const cv::Point2d via = Apply(bc, in_b);
        const cv::Point2d straight = Apply(ac, p);
        worst = std::max(worst, std::hypot(via.x - straight.x, via.y - straight.y));
      }
      if (worst < 0) continue;  // no common ground to test
      const double limit = kLoopErrorPx * SizeFactor(pb);
      const int k_bc = index[{std::min(b, c), std::max(b, c)}];
      const int k_ac = index[{std::min(a, c), std::max(a, c)}];
      for (int q : {static_cast<int>(k), k_bc, k_ac}) {
        (worst < limit ? good : bad)[q] += 1;
      }
    }
  }
  std::vector<PhotoPair> kept;
  *dropped = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (bad[k] > good[k]) {
      ++*dropped;
      continue;
    }
    kept.push_back(std::move(pairs[k]));
  }
  return kept;
}

double CircularMean(const std::vector<std::pair<double, double>>& angle_weight) {
  double sx = 0, sy = 0;
  for (auto [a, w] : angle_weight) {
    sx += w * std::cos(a);
    sy += w * std::sin(a);
  }
  return std::atan2(sy, sx);
}

// Headings (ENU yaw) of the photos: from the tags when they have one;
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
      yaw[i] = (90.0 - p.heading_deg) * kPi / 180.0;
      known[i] = 1;
    } else if (!votes[i].empty()) {
      yaw[i] = CircularMean(votes[i]);
    }
    if (p.has_heading || !votes[i].empty()) all.push_back({yaw[i], 1.0});
  }
  const double fleet = all.empty() ? 0.0 : CircularMean(all);
  for (int i = 0; i < n; ++i) {
    if (!known[i] && votes[i].empty()) yaw[i] = fleet;
  }
  for (int iteration = 0; iteration < 5; ++iteration) {
    std::vector<std::vector<std::pair<double, double>>> est(n);
    for (const PhotoPair& pr : pairs) {
      const cv::Matx33d& h = pr.a_to_b;
      const double phi = std::atan2(h(1, 0) - h(0, 1), h(0, 0) + h(1, 1));  // yaw_b - yaw_a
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
        if (std::fabs(std::remainder(a - mean, 2 * kPi)) < 20.0 * kPi / 180.0) close.push_back({a, w});
      }
      next[i] = close.empty() ? mean : CircularMean(close);
    }
    yaw = next;
  }
  return yaw;
}

struct Track {
  std::vector<std::pair<int, int>> obs;  // (photo, point)
  double xyz[3];  // the ground point: easting, northing, height above the plane
};

// Up to `count` of a pair's matches, spread over the first photo: taken in
// turn from the cells of an 8 x 6 grid (so that the corners, where the lens
// distortion shows, keep theirs), in match order within a cell.
std::vector<size_t> SpreadMatches(const PhotoPair& pr, const PhotoFeatures& fa, int width,
                                  int height, int count) {
  std::vector<size_t> out;
  if (static_cast<int>(pr.matches.size()) <= count) {
    for (size_t k = 0; k < pr.matches.size(); ++k) out.push_back(k);
    return out;
  }
  constexpr int kCols = 8, kRows = 6;
  std::vector<std::vector<size_t>> cells(kCols * kRows);
  for (size_t k = 0; k < pr.matches.size(); ++k) {
    cells[GridCell(fa.points[pr.matches[k].first], width, height, kCols, kRows)].push_back(k);
  }
  for (size_t round = 0; static_cast<int>(out.size()) < count; ++round) {
    bool any = false;
    for (const std::vector<size_t>& c : cells) {
      if (round < c.size() && static_cast<int>(out.size()) < count) {
        out.push_back(c[round]);
        any = true;
      }
    }
    if (!any) break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Tracks: features linked by matches across photos, each seen at most once
// per photo, its ground point started from the mean back-projection.
std::vector<Track> BuildTracks(const std::vector<PhotoPair>& pairs,
                               const std::vector<PhotoFeatures>& features, const BundleResult& b,
                               int n) {
  std::vector<int> offset(n + 1, 0);
  for (int i = 0; i < n; ++i) offset[i + 1] = offset[i] + static_cast<int>(features[i].points.size());
  UnionFind uf(offset[n]);
  std::vector<std::vector<size_t>> chosen(pairs.size());
  const int per_pair = MatchesPerPair(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    const Intrinsics& in = b.intrinsics[b.cameras[pairs[p].a].intrinsics];
    chosen[p] = SpreadMatches(pairs[p], features[pairs[p].a], in.width, in.height, per_pair);
  }
  auto each_match = [&](auto&& fn) {
    for (size_t p = 0; p < pairs.size(); ++p) {
      for (size_t k : chosen[p]) fn(pairs[p], pairs[p].matches[k]);
    }
  };
  each_match([&](const PhotoPair& pr, std::pair<int, int> m) {
    uf.Join(offset[pr.a] + m.first, offset[pr.b] + m.second);
  });
  std::map<int, std::vector<std::pair<int, int>>> track_obs;
  std::vector<char> used(offset[n], 0);
  each_match([&](const PhotoPair& pr, std::pair<int, int> m) {
    for (auto [photo, idx] : {std::pair{pr.a, m.first}, {pr.b, m.second}}) {
      const int key = offset[photo] + idx;
      if (used[key]) continue;
      used[key] = 1;
      track_obs[uf.Find(key)].push_back({photo, idx});
    }
  });
  std::vector<Track> tracks;
  for (auto& [root, obs] : track_obs) {
    if (obs.size() < 2) continue;
    std::vector<int> photos;
    for (auto [p, i] : obs) photos.push_back(p);
    std::sort(photos.begin(), photos.end());
    if (std::adjacent_find(photos.begin(), photos.end()) != photos.end()) continue;
    Track t;
    t.obs = obs;
    double sx = 0, sy = 0;
    int cnt = 0;
    for (auto [p, i] : obs) {
      const cv::Point2f pt = features[p].points[i];
      const Eigen::Vector2d g = BackProject(b, p, pt.x, pt.y);
      if (!std::isfinite(g.x())) continue;
      sx += g.x();
      sy += g.y();
      ++cnt;
    }
    if (cnt == 0) continue;
    t.xyz[0] = sx / cnt;
    t.xyz[1] = sy / cnt;
    t.xyz[2] = 0.0;
    tracks.push_back(std::move(t));
  }
  return tracks;
}

// Median distance, in b's pixels, between b's points and a's points carried
// through the ground plane by the adjusted cameras (`view`: the block with
// the adjusted intrinsics).
double PairMedianError(const PhotoPair& pr, const std::vector<PhotoFeatures>& features,
                       const BundleResult& view) {
  std::vector<double> err;
  const int step = std::max<int>(1, static_cast<int>(pr.matches.size()) / 50);
  for (size_t k = 0; k < pr.matches.size(); k += step) {
    const cv::Point2f pa = features[pr.a].points[pr.matches[k].first];
    const cv::Point2f pb = features[pr.b].points[pr.matches[k].second];
    const Eigen::Vector2d g = BackProject(view, pr.a, pa.x, pa.y);
    bool ok = false;
    const cv::Point2d q = ProjectD(view, pr.b, Eigen::Vector3d(g.x(), g.y(), view.ground_z_m), &ok);
    err.push_back(ok ? std::hypot(q.x - pb.x, q.y - pb.y) : 1e9);
  }
  return Median(err);
}

// The unknowns other than the ground points, in one block of memory in a
// fixed order: each camera's rotation and centre, each camera model's
// intrinsics, the ground's height. Ceres orders the parameter blocks of an
// elimination group by their addresses, so blocks in separate vectors came
// in an order that changed with the heap from run to run, and the reduced
// system's sums with it (Seneca's nine photos gave two maps, a pixel apart).
class PoseBlock {
 public:
  PoseBlock(const BundleResult& b, const std::vector<std::array<double, 3>>& intr)
      : n_(b.cameras.size()), v_(6 * n_ + 3 * intr.size() + 1) {
    for (size_t i = 0; i < n_; ++i) {
      std::copy_n(b.cameras[i].angle_axis.data(), 3, angle_axis(i));
      std::copy_n(b.cameras[i].center.data(), 3, center(i));
    }
    for (size_t k = 0; k < intr.size(); ++k) std::copy_n(intr[k].data(), 3, intrinsics(k));
    *ground_z() = b.ground_z_m;
  }
  double* angle_axis(size_t i) { return &v_[6 * i]; }
  double* center(size_t i) { return &v_[6 * i + 3]; }
  double* intrinsics(size_t k) { return &v_[6 * n_ + 3 * k]; }
  double* ground_z() { return &v_.back(); }
  void CopyOut(BundleResult* b, std::vector<std::array<double, 3>>* intr) {
    for (size_t i = 0; i < n_; ++i) {
      std::copy_n(angle_axis(i), 3, b->cameras[i].angle_axis.data());
      std::copy_n(center(i), 3, b->cameras[i].center.data());
    }
    for (size_t k = 0; k < intr->size(); ++k) std::copy_n(intrinsics(k), 3, (*intr)[k].data());
    b->ground_z_m = *ground_z();
  }

 private:
  size_t n_;
  std::vector<double> v_;
};

// Two Ceres passes: all observations, then without those beyond 4 px.
// The tie points on the plane, or with `free_heights` each at its own
// height (pulled towards the plane by PointHeightPrior).
void Solve(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
           const MosaicOptions& o, bool free_heights, std::vector<Track>* tracks,
           std::vector<std::array<double, 3>>* intrinsics, BundleResult* result) {
  BundleResult& b = *result;
  std::vector<std::array<double, 3>>& intr = *intrinsics;
  const int n = static_cast<int>(set.photos.size());
  std::vector<char> active;
  for (int pass = 0; pass < 2; ++pass) {
    ReleaseFreedMemory();  // the last pass's problem and solver
    // One loss for every observation (it holds no state): a separate one
    // each was 4.7 million small allocations at 10 000 photos.
    ceres::HuberLoss huber(2.0);
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    PoseBlock x(b, intr);
    std::vector<int> obs_count(n, 0);
    size_t obs_index = 0;
    for (Track& t : *tracks) {
      for (auto [p, i] : t.obs) {
        const bool keep = pass == 0 || active[obs_index];
        ++obs_index;
        if (!keep) continue;
        const Intrinsics& in = b.intrinsics[b.cameras[p].intrinsics];
        const cv::Point2f pt = features[p].points[i];
        ceres::CostFunction* cost =
            free_heights
                ? static_cast<ceres::CostFunction*>(
                      new ceres::AutoDiffCostFunction<ReprojectionError<true>, 2, 3, 3, 3, 1, 3>(
                          new ReprojectionError<true>(pt.x, pt.y, in.aspect, in.cx, in.cy)))
                : new ceres::AutoDiffCostFunction<ReprojectionError<false>, 2, 3, 3, 3, 1, 2>(
                      new ReprojectionError<false>(pt.x, pt.y, in.aspect, in.cx, in.cy));
        problem.AddResidualBlock(cost, &huber, x.angle_axis(p), x.center(p),
                                 x.intrinsics(b.cameras[p].intrinsics), x.ground_z(), t.xyz);
        ++obs_count[p];
      }
      if (free_heights && problem.HasParameterBlock(t.xyz)) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PointHeightPrior, 1, 3>(new PointHeightPrior),
            nullptr, t.xyz);
      }
    }
    b.gcp_observations = 0;
    if (o.use_gcps) {
      for (const GcpObservation& g : set.gcps) {
        const Intrinsics& in = b.intrinsics[b.cameras[g.photo].intrinsics];
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GcpError, 2, 3, 3, 3>(
                                     new GcpError(g, in.aspect, in.cx, in.cy)),
                                 &huber, x.angle_axis(g.photo),
                                 x.center(g.photo), x.intrinsics(b.cameras[g.photo].intrinsics));
        ++b.gcp_observations;
      }
    }
    for (int i = 0; i < n; ++i) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GpsPrior, 3, 3>(new GpsPrior(
                                   Eigen::Vector3d(set.photos[i].gps.x(), set.photos[i].gps.y(),
                                                   b.cameras[i].altitude_prior_m),
                                   o.gps_sigma_m,
                                   set.photos[i].has_altitude ? o.gps_vertical_sigma_m : 0.0)),
                               nullptr, x.center(i));
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TiltPrior, 2, 3>(new TiltPrior),
                               nullptr, x.angle_axis(i));
    }
    for (size_t k = 0; k < intr.size(); ++k) {
      if (!problem.HasParameterBlock(x.intrinsics(k))) continue;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FocalPrior, 1, 3>(
                                   new FocalPrior(b.intrinsics[k].f)),
                               nullptr, x.intrinsics(k));
    }
    if (problem.HasParameterBlock(x.ground_z()) && o.use_gcps && set.gcps.empty()) {
      // Without ground control the plane's height is tied to the GPS
      // altitudes only through the image scale; nothing more to add.
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_SCHUR;
    // The ground points are eliminated first: telling Ceres so spares it
    // the search for an independent set.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (Track& t : *tracks) {
      if (problem.HasParameterBlock(t.xyz)) ordering->AddElementToGroup(t.xyz, 0);
    }
    std::vector<double*> blocks;
    problem.GetParameterBlocks(&blocks);
    for (double* p : blocks) {
      if (!ordering->IsMember(p)) ordering->AddElementToGroup(p, 1);
    }
    so.linear_solver_ordering = ordering;
    so.max_num_iterations = o.max_iterations;
    so.num_threads = 1;  // deterministic: the Schur sums in one order
    so.function_tolerance = 1e-7;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    x.CopyOut(&b, &intr);
    b.iterations += static_cast<int>(summary.iterations.size());
    for (int i = 0; i < n; ++i) b.cameras[i].observations = obs_count[i];
    for (size_t k = 0; k < intr.size(); ++k) {
      b.intrinsics[k].k1 = intr[k][1];
      b.intrinsics[k].k2 = intr[k][2];
    }
    if (pass == 0) active.assign(obs_index, 1);
    double sq = 0;
    int cnt = 0;
    long long unknowns = 0;  // of the tie points seen
    size_t oi = 0;
    for (Track& t : *tracks) {
      const int before = cnt;
      for (auto [p, i] : t.obs) {
        const size_t here = oi++;
        if (!active[here]) continue;
        const CameraEstimate& cam = b.cameras[p];
        const Intrinsics& in = b.intrinsics[cam.intrinsics];
        const double world[3] = {t.xyz[0], t.xyz[1], b.ground_z_m + t.xyz[2]};
        double px[2];
        ProjectToPixel(cam.angle_axis.data(), cam.center.data(), intr[cam.intrinsics].data(),
                       in.aspect, in.cx, in.cy, world, px);
        const cv::Point2f pt = features[p].points[i];
        const double e2 = (px[0] - pt.x) * (px[0] - pt.x) + (px[1] - pt.y) * (px[1] - pt.y);
        if (pass == 0 && e2 > 16.0) {
          active[here] = 0;
          continue;
        }
        sq += e2;
        ++cnt;
      }
      if (cnt > before) unknowns += free_heights ? 3 : 2;
    }
    b.reprojection_rms_px = cnt ? std::sqrt(sq / cnt) : 0.0;
    // Per degree of freedom: a free height fits some of the noise too.
    const double dof = 2.0 * cnt - static_cast<double>(unknowns);
    b.reprojection_sigma_px = dof > 0 ? std::sqrt(sq / dof) : 0.0;
    b.observations = cnt;
  }
}

}  // namespace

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

// What the pairs' image motion says against their GPS baselines: each
// photo's height above the ground (from the scale) and heading.
struct PairVotes {
  std::vector<std::vector<double>> heights;                      // per photo, m
  std::vector<double> grounds;                                   // altitude - height, per vote
  std::vector<std::vector<std::pair<double, double>>> yaw;       // (angle, weight)
};

// Step 2.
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
    v.yaw[pr.b].push_back({world_angle - image_angle + kPi / 2, d.norm()});
    // And in a's image: a's displacement seen from b, mapped back.
    const cv::Point2d cb(pb.width_px / 2.0, pb.height_px / 2.0);
    const cv::Point2d ha = Apply(pr.a_to_b.inv(), cb);
    const cv::Point2d Da = cb - ha;
    v.yaw[pr.a].push_back({world_angle + kPi - std::atan2(-Da.y, Da.x) + kPi / 2, d.norm()});
  }
  return v;
}

// The photos in capture order: EXIF time, then name.
std::vector<int> CaptureOrder(const PhotoSet& set) {
  std::vector<int> order(set.photos.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(set.photos[a].capture_time, set.photos[a].name) <
           std::tie(set.photos[b].capture_time, set.photos[b].name);
  });
  return order;
}

constexpr double kMaxGimbalTiltDeg = 20.0;  // from nadir: an oblique photo beyond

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
    const double pitch_rad = p.has_attitude ? -tilt * kPi / 180.0 : 0.0;
    b->cameras[i].angle_axis = AngleAxisFor(b->cameras[i].center, yaw[i], pitch_rad);
  }
  return left_out;
}

// Step 4: pairs that disagree with the geotags (the centre of a, mapped to
// b by the matches, against where the geotags put it) are fitted again on
// the candidate matches that agree with the geotags, and dropped when too
// few do: repeated vine rows can fool RANSAC by a row or more. Then the
// pairs that break loops of three.
std::vector<PhotoPair> CheckAgainstGeotags(const PhotoSet& set,
                                           const std::vector<PhotoFeatures>& features,
                                           const MosaicOptions& o, std::vector<PhotoPair> pairs,
                                           BundleResult* result) {
  const BundleResult& b = *result;
  const double tol = o.geotag_tolerance_sigma * std::sqrt(2.0) * o.gps_sigma_m;
  auto height = [&](int c) { return b.cameras[c].center.z() - b.ground_z_m; };
  auto predict = [&](const PhotoPair& pr, cv::Point2d in_a, bool* ok) {
    const Eigen::Vector2d g = BackProject(b, pr.a, in_a.x, in_a.y);
    return ProjectD(b, pr.b, Eigen::Vector3d(g.x(), g.y(), b.ground_z_m), ok);
  };
  auto disagreement_m = [&](const PhotoPair& pr, double* allowed) {
    const Photo& pa = set.photos[pr.a];
    const double h_b = height(pr.b);
    const double gsd_b = h_b / set.photos[pr.b].focal_px;
    *allowed = tol + 0.1 * h_b;  // and the attitude's share
    const cv::Point2d ca(pa.width_px / 2.0, pa.height_px / 2.0);
    bool ok = false;
    const cv::Point2d predicted = predict(pr, ca, &ok);
    const cv::Point2d measured = Apply(pr.a_to_b, ca);
    return ok ? std::hypot(predicted.x - measured.x, predicted.y - measured.y) * gsd_b : 1e9;
  };
  // The geotags' and attitudes' own spread, where it is wider than the
  // stated accuracies (a fixed wing banks in its turns; old GPS): the
  // disagreements' median plus three robust sigmas. Pairs that repeated
  // rows fooled stand out from it; the loops and the bundle check the rest.
  std::vector<double> first(pairs.size()), fixed(pairs.size()), spread;
  for (size_t k = 0; k < pairs.size(); ++k) first[k] = disagreement_m(pairs[k], &fixed[k]);
  const double median = Median(first);
  for (double d : first) spread.push_back(std::fabs(d - median));
  const double observed = median + 3.0 * 1.4826 * Median(spread);
  auto widened = [&](double allowed) {
    return std::isfinite(observed) ? std::max(allowed, observed) : allowed;
  };
  auto within = [&](const PhotoPair& pr, double* allowed) {
    const double d = disagreement_m(pr, allowed);
    *allowed = widened(*allowed);
    return d <= *allowed;
  };
  std::vector<PhotoPair> kept;
  for (size_t k = 0; k < pairs.size(); ++k) {
    PhotoPair& pr = pairs[k];
    double allowed = widened(fixed[k]);
    if (first[k] <= allowed) {
      kept.push_back(std::move(pr));
      continue;
    }
    ++result->pairs_refitted;
    const double tol_px = allowed / (height(pr.b) / set.photos[pr.b].focal_px);
    const bool refit = RefitPair(features, o, [&](cv::Point2f p, cv::Point2f q) {
      bool ok = false;
      const cv::Point2d e = predict(pr, cv::Point2d(p.x, p.y), &ok);
      return ok && std::hypot(e.x - q.x, e.y - q.y) <= tol_px;
    }, &pr);
    if (refit && within(pr, &allowed)) {
      kept.push_back(std::move(pr));
    } else {
      ++result->pairs_rejected_geotag;
    }
  }
  return DropInconsistentLoops(std::move(kept), features, set, &result->pairs_rejected_loops);
}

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

// The tie points off the plane: the block adjusted once more from the
// plane's solution with each point's height free, kept when its error per
// degree of freedom (a free height fits some of the points' noise too) is
// at most kFreeHeightsBetter of the plane's. Relief the plane cannot hold
// otherwise bends the poses: Seneca's fields (1.5 m of relief) reproject
// at 0.74 px instead of 1.27; Belmonte's flat vineyard keeps the plane.
void FreeTheHeights(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
                    const MosaicOptions& o, std::vector<Track>* tracks,
                    std::vector<std::array<double, 3>>* intr, BundleResult* b) {
  const BundleResult plane = *b;
  const std::vector<std::array<double, 3>> plane_intr = *intr;
  std::vector<std::array<double, 3>> plane_points(tracks->size());
  for (size_t k = 0; k < tracks->size(); ++k) {
    std::copy_n((*tracks)[k].xyz, 3, plane_points[k].data());
  }
  Solve(set, features, o, true, tracks, intr, b);
  const double free_sigma = b->reprojection_sigma_px;
  b->free_heights = free_sigma <= kFreeHeightsBetter * plane.reprojection_sigma_px;
  if (!b->free_heights) {
    *b = plane;
    *intr = plane_intr;
    for (size_t k = 0; k < tracks->size(); ++k) {
      std::copy_n(plane_points[k].data(), 3, (*tracks)[k].xyz);
    }
  }
  b->free_heights_sigma_px = free_sigma;
  b->plane_sigma_px = plane.reprojection_sigma_px;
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
      const cv::Point2d px = ProjectD(b, g.photo, g.world, &ok);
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

// Step 7: the tracks as tie points, for the ground surface: their
// observations by registered photos, two or more.
void KeepTiePoints(const std::vector<PhotoFeatures>& features, const std::vector<Track>& tracks,
                   BundleResult* b) {
  for (const Track& t : tracks) {
    TiePoint tp;
    tp.xy = Eigen::Vector2d(t.xyz[0], t.xyz[1]);
    tp.z_m = b->ground_z_m + t.xyz[2];  // 0 on the plane
    for (auto [p, i] : t.obs) {
      if (!b->cameras[p].registered) continue;
      const cv::Point2f pt = features[p].points[i];
      tp.seen.emplace_back(p, Eigen::Vector2d(pt.x, pt.y));
    }
    if (tp.seen.size() >= 2) b->tie_points.push_back(std::move(tp));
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
