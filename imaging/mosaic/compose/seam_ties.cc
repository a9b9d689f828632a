#include "imaging/mosaic/compose/seam_ties.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "imaging/mosaic/compose/ortho.h"
#include "imaging/mosaic/compose/seam_shift.h"
#include "core/stopwatch.h"

namespace fleetmap::imaging {
namespace {

constexpr int kPatch = 48;              // side of the compared views, reduced pixels
constexpr double kMinResponse = 0.3;    // phase correlation peak of a clear match
constexpr double kConvergedPx = 0.2;    // the last correction, reduced pixels
constexpr int kRounds = 5;
constexpr double kEdgeMarginPx = kPatch;  // from the photo's border, reduced pixels

// A point of a seam: the ground there and the two photos that meet.
struct SeamPoint {
  Eigen::Vector2d xy;
  int a, b;
};

double HeightAt(const GroundSurface* ground, const BundleResult& b, const Eigen::Vector2d& xy) {
  return ground ? ground->HeightAt(xy.x(), xy.y()) : b.ground_z_m;
}

// Photo c's full-size pixel of ground point xy on the ground; false when
// it is behind the camera or within `margin` (full-size pixels) of the
// border.
bool PixelOf(const BundleResult& b, const GroundSurface* ground, int c, const Eigen::Vector2d& xy,
             double margin, Eigen::Vector2d* px) {
  double u, v;
  if (!ProjectPoint(b, c, Eigen::Vector3d(xy.x(), xy.y(), HeightAt(ground, b, xy)), &u, &v)) {
    return false;
  }
  const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
  *px = Eigen::Vector2d(u, v);
  return u >= margin && v >= margin && u <= in.width - margin && v <= in.height - margin;
}

// The seams between the photos in `used`: for each pair whose nadirs are
// near, points on their bisector every `step_m` where no other photo's
// nadir is nearer and both photos see the ground `margin_px[c]` (full-size
// pixels) inside their borders.
std::vector<SeamPoint> SeamPoints(const BundleResult& b, const GroundSurface* ground,
                                  const std::vector<int>& used, double step_m, double reach_m,
                                  const std::vector<double>& margin_px) {
  std::vector<SeamPoint> out;
  const auto centre = [&](int c) { return Eigen::Vector2d(b.cameras[c].center.head<2>()); };
  for (int a : used) {
    std::vector<int> near;
    for (int c : used) {
      if (c != a && (centre(c) - centre(a)).norm() < 2 * reach_m) near.push_back(c);
    }
    for (int bb : near) {
      if (bb < a) continue;
      const Eigen::Vector2d ca = centre(a), cb = centre(bb);
      const Eigen::Vector2d mid = 0.5 * (ca + cb), along(-(cb - ca).y(), (cb - ca).x());
      const Eigen::Vector2d dir = along.normalized();
      for (double t = -reach_m; t <= reach_m; t += step_m) {
        const Eigen::Vector2d x = mid + t * dir;
        const double da = (x - ca).squaredNorm();
        bool seam = true;
        for (int c : near) {
          if (c != bb && (x - centre(c)).squaredNorm() < da) {
            seam = false;
            break;
          }
        }
        Eigen::Vector2d pa, pb;
        if (seam && PixelOf(b, ground, a, x, margin_px[a], &pa) &&
            PixelOf(b, ground, bb, x, margin_px[bb], &pb)) {
          out.push_back({x, a, bb});
        }
      }
    }
  }
  return out;
}

// The view of `image` (reduced pixels, index coordinates) around `centre`
// through the 2 x 2 map `m` from patch offsets to image offsets.
cv::Mat View(const cv::Mat& image, const Eigen::Vector2d& centre, const Eigen::Matrix2d& m) {
  const double c = (kPatch - 1) / 2.0;
  const Eigen::Vector2d t = centre - m * Eigen::Vector2d(c, c);
  const cv::Matx23d warp(m(0, 0), m(0, 1), t.x(), m(1, 0), m(1, 1), t.y());
  cv::Mat out;
  cv::warpAffine(image, out, warp, cv::Size(kPatch, kPatch), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  out.convertTo(out, CV_64F);
  return out;
}

// Ties one seam point: where photo s.a sees it (`pa`, full-size pixels)
// and where photo s.b sees the same ground (`pb`), from their reduced
// decodes `ga` and `gb`; false when the views do not agree.
bool TieSeamPoint(const BundleResult& b, const GroundSurface* ground, const SeamPoint& s,
                  const cv::Mat& ga, const cv::Mat& gb, const cv::Mat& hann, Eigen::Vector2d* pa,
                  Eigen::Vector2d* pb) {
  constexpr double kStepM = 0.25;  // for the local map between the two photos
  Eigen::Vector2d a0, b0, ax, bx, ay, by;
  if (!PixelOf(b, ground, s.a, s.xy, 0, &a0) || !PixelOf(b, ground, s.b, s.xy, 0, &b0) ||
      !PixelOf(b, ground, s.a, s.xy + Eigen::Vector2d(kStepM, 0), 0, &ax) ||
      !PixelOf(b, ground, s.b, s.xy + Eigen::Vector2d(kStepM, 0), 0, &bx) ||
      !PixelOf(b, ground, s.a, s.xy + Eigen::Vector2d(0, kStepM), 0, &ay) ||
      !PixelOf(b, ground, s.b, s.xy + Eigen::Vector2d(0, kStepM), 0, &by)) {
    return false;
  }
  const Intrinsics& ia = b.intrinsics[b.cameras[s.a].intrinsics];
  const Intrinsics& ib = b.intrinsics[b.cameras[s.b].intrinsics];
  const double sa = static_cast<double>(ia.width) / ga.cols, sb = static_cast<double>(ib.width) / gb.cols;
  Eigen::Matrix2d ja, jb;  // ground offsets -> reduced pixels
  ja.col(0) = (ax - a0) / (kStepM * sa);
  ja.col(1) = (ay - a0) / (kStepM * sa);
  jb.col(0) = (bx - b0) / (kStepM * sb);
  jb.col(1) = (by - b0) / (kStepM * sb);
  if (std::fabs(ja.determinant()) < 1e-12) return false;
  const Eigen::Matrix2d a_to_b = jb * ja.inverse();
  // Index coordinates of the reduced images.
  const Eigen::Vector2d ca = a0 / sa - Eigen::Vector2d(0.5, 0.5);
  Eigen::Vector2d cb = b0 / sb - Eigen::Vector2d(0.5, 0.5);
  const cv::Mat va = View(ga, ca, Eigen::Matrix2d::Identity());
  // Phase correlation's sub-pixel peak falls short of a large shift: again
  // around each correction until it is small.
  for (int round = 0;; ++round) {
    cv::Mat vb = View(gb, cb, a_to_b);
    double response = 0;
    const cv::Point2d d = PhaseShift(va, vb, hann, &response);
    if (!(response >= kMinResponse) || std::hypot(d.x, d.y) > kPatch / 4.0) return false;
    cb += a_to_b * Eigen::Vector2d(d.x, d.y);
    if (std::hypot(d.x, d.y) <= kConvergedPx) break;
    if (round + 1 == kRounds) return false;
  }
  *pa = a0;
  *pb = (cb + Eigen::Vector2d(0.5, 0.5)) * sb;
  return true;
}

}  // namespace

SeamTies AddSeamTiePoints(const PhotoSet& set, const GroundSurface* ground,
                          const MosaicOptions& options, BundleResult* result) {
  const auto start = std::chrono::steady_clock::now();
  BundleResult& b = *result;
  SeamTies out;
  if (!(options.seam_tie_step_m > 0)) return out;
  std::vector<int> used;
  for (size_t c = 0; c < b.cameras.size(); ++c) {
    if (b.cameras[c].registered && c < b.component.size() && b.component[c] == b.largest_group) {
      used.push_back(static_cast<int>(c));
    }
  }
  if (used.size() < 2) return out;
  // How far a seam can reach: the photos' ground footprint, half its diagonal.
  std::vector<double> reach;
  for (int c : used) {
    const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
    const double height = b.cameras[c].center.z() - b.ground_z_m;
    reach.push_back(0.5 * std::hypot(in.width, in.height) * height / in.f);
  }
  std::nth_element(reach.begin(), reach.begin() + reach.size() / 2, reach.end());
  const double reach_m = reach[reach.size() / 2];
  // A patch's width inside the border, in each photo's full-size pixels.
  std::vector<double> margin_px(set.photos.size(), 0.0);
  for (int c : used) {
    margin_px[c] = kEdgeMarginPx * std::max(1.0, static_cast<double>(set.photos[c].width_px) /
                                                     options.feature_width_px);
  }
  std::vector<SeamPoint> points =
      SeamPoints(b, ground, used, options.seam_tie_step_m, reach_m, margin_px);
  out.tried = static_cast<int>(points.size());
  // By photo pair, so that each worker's two photos stay decoded.
  std::sort(points.begin(), points.end(), [](const SeamPoint& p, const SeamPoint& q) {
    return std::tie(p.a, p.b) < std::tie(q.a, q.b);
  });
  std::vector<std::pair<size_t, size_t>> runs;  // [begin, end) of each pair
  for (size_t k = 0; k < points.size();) {
    size_t e = k;
    while (e < points.size() && points[e].a == points[k].a && points[e].b == points[k].b) ++e;
    runs.emplace_back(k, e);
    k = e;
  }
  PhotoCache cache(set, options.cache_mb, options.feature_width_px);
  cv::Mat hann;
  cv::createHanningWindow(hann, cv::Size(kPatch, kPatch), CV_64F);
  std::vector<std::vector<TiePoint>> found(runs.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(runs.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const auto [begin, end] = runs[k];
      const std::shared_ptr<const cv::Mat> ga = cache.Get(points[begin].a);
      const std::shared_ptr<const cv::Mat> gb = cache.Get(points[begin].b);
      if (ga->empty() || gb->empty()) continue;
      for (size_t i = begin; i < end; ++i) {
        Eigen::Vector2d pa, pb;
        if (!TieSeamPoint(b, ground, points[i], *ga, *gb, hann, &pa, &pb)) continue;
        TiePoint tp;
        tp.xy = points[i].xy;
        tp.z_m = HeightAt(ground, b, points[i].xy);
        tp.seen = {{points[i].a, pa}, {points[i].b, pb}};
        found[k].push_back(std::move(tp));
      }
    }
  });
  for (std::vector<TiePoint>& f : found) {
    out.added += static_cast<int>(f.size());
    for (TiePoint& tp : f) b.tie_points.push_back(std::move(tp));
  }
  out.time_s = SecondsSince(start);
  return out;
}

}  // namespace fleetmap::imaging
