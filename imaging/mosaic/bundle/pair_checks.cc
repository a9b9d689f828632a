#include "imaging/mosaic/bundle/pair_checks.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "imaging/mosaic/features/homography.h"
#include "imaging/mosaic/median.h"

namespace fleetmap::imaging::bundle {
namespace {

// A loop of three homographies closes within this, in photos of
// kReferenceDiagonalPx (1280 x 960), and in proportion in larger ones
// (a homography misses lens distortion by more pixels there); a repeated
// vine row is several times farther.
constexpr double kLoopErrorPx = 12.0;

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

}  // namespace

double SizeFactor(const Photo& p) {
  return std::max(1.0, std::hypot(p.width_px, p.height_px) / kReferenceDiagonalPx);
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
    const cv::Point2d q = ProjectPixel(view, pr.b, Eigen::Vector3d(g.x(), g.y(), view.ground_z_m), &ok);
    err.push_back(ok ? std::hypot(q.x - pb.x, q.y - pb.y) : 1e9);
  }
  return Median(err);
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
    return ProjectPixel(b, pr.b, Eigen::Vector3d(g.x(), g.y(), b.ground_z_m), ok);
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

}  // namespace fleetmap::imaging::bundle
