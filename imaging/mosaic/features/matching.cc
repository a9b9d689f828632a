#include "imaging/mosaic/features/matching.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgcodecs.hpp>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <set>

#include "imaging/mosaic/grid_cell.h"
#include "imaging/mosaic/features/homography.h"

namespace fleetmap::imaging {
namespace {

// Anchor inliers that make a coarse homography worth guiding with.
constexpr int kCoarseInliers = 12;
// The guided search radius, in RANSAC thresholds.
constexpr double kGuideRadius = 3.0;
// Fewer inliers than this among the strongest features, and a pair is
// matched again with every feature (the bundle takes up to 100 a pair).
constexpr int kEnoughGuidedInliers = 100;

// ORB's FAST threshold: 20 grey levels, and 10 for a photo with too little
// contrast to give its features at 20 (bare soil, haze).
constexpr int kFastThreshold = 20, kLowContrastFastThreshold = 10;

// Nadir photos from one altitude differ little in scale: a short pyramid
// (`pyramid_levels`, 3: 1 to 1.44) is enough, and its finest levels are the
// most accurate.
cv::Ptr<cv::Feature2D> MakeDetector(const MosaicOptions& o, int fast_threshold = kFastThreshold) {
  if (o.features == FeatureDetector::kOrb) {
    return cv::ORB::create(o.max_features, 1.2f, o.pyramid_levels, 31, 0, 2,
                           cv::ORB::HARRIS_SCORE, 31, fast_threshold);
  }
  // 256-bit descriptors, whole 64-bit words for the Hamming matcher (the
  // full 486 bits went to FLANN, which takes floats only, and failed).
  if (o.features == FeatureDetector::kAkaze) return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 256);
  return cv::SIFT::create(o.max_features);
}

// Hamming distance of two binary descriptors of `words` 64-bit words.
inline int HammingWords(const std::uint64_t* qa, const std::uint64_t* qb, int words) {
  int d = 0;
  for (int w = 0; w < words; ++w) d += __builtin_popcountll(qa[w] ^ qb[w]);
  return d;
}

// Two nearest neighbours of each binary descriptor of `a` among those of
// `b`, by Hamming distance, exhaustively: deterministic, where FLANN's LSH
// tables are random.
using Knn2 = std::vector<std::array<std::pair<int, int>, 2>>;  // (distance, index)

inline void Knn2Rows(const cv::Mat& a, const cv::Mat& b, Knn2* out) {
  const int words = a.cols / 8;
  for (int i = 0; i < a.rows; ++i) {
    const auto* qa = a.ptr<std::uint64_t>(i);
    std::pair<int, int> best{1 << 30, -1}, second{1 << 30, -1};
    for (int j = 0; j < b.rows; ++j) {
      const int d = HammingWords(qa, b.ptr<std::uint64_t>(j), words);
      if (d < second.first) {
        if (d < best.first) {
          second = best;
          best = {d, j};
        } else {
          second = {d, j};
        }
      }
    }
    (*out)[i] = {best, second};
  }
}

// The same loop compiled for CPUs with the popcnt instruction.
__attribute__((target("popcnt"))) void Knn2RowsPopcnt(const cv::Mat& a, const cv::Mat& b,
                                                        Knn2* out) {
  Knn2Rows(a, b, out);
}

Knn2 HammingKnn2(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.type() == CV_8U && b.type() == CV_8U && a.cols == b.cols && a.cols % 8 == 0);
  static const bool popcnt = __builtin_cpu_supports("popcnt");
  Knn2 out(a.rows);
  if (popcnt) {
    Knn2RowsPopcnt(a, b, &out);
  } else {
    Knn2Rows(a, b, &out);
  }
  return out;
}

// Puts keypoints and their descriptors' rows in `order`.
void Reorder(const std::vector<int>& order, std::vector<cv::KeyPoint>* kps, cv::Mat* descriptors) {
  std::vector<cv::KeyPoint> sorted(kps->size());
  cv::Mat rows(descriptors->rows, descriptors->cols, descriptors->type());
  for (size_t k = 0; k < order.size(); ++k) {
    sorted[k] = (*kps)[order[k]];
    if (order[k] < descriptors->rows) descriptors->row(order[k]).copyTo(rows.row(static_cast<int>(k)));
  }
  *kps = std::move(sorted);
  *descriptors = rows;
}

// Orders keypoints and their descriptors' rows by response, strongest
// first (ties by index).
void StrongestFirst(std::vector<cv::KeyPoint>* kps, cv::Mat* descriptors) {
  std::vector<int> order(kps->size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return (*kps)[a].response > (*kps)[b].response; });
  Reorder(order, kps, descriptors);
}

// The indices of `kps` (strongest first) with up to `count` spread over a
// `cols` x `rows` grid over the image first, at most their share from each
// cell (so that a textured corner does not take them all), then the rest,
// each part strongest first.
std::vector<int> SpreadOrder(const std::vector<cv::KeyPoint>& kps, cv::Size image, int count,
                             int cols, int rows) {
  const int share = (count + cols * rows - 1) / (cols * rows);
  std::vector<int> in_cell(cols * rows, 0);
  std::vector<int> picked, rest;
  for (int k = 0; k < static_cast<int>(kps.size()); ++k) {
    const int cell = GridCell(kps[k].pt, image.width, image.height, cols, rows);
    if (static_cast<int>(picked.size()) < count && in_cell[cell] < share) {
      ++in_cell[cell];
      picked.push_back(k);
    } else {
      rest.push_back(k);
    }
  }
  picked.insert(picked.end(), rest.begin(), rest.end());
  return picked;
}

// The features matched in every pair, spread over a fine grid: the
// strongest responses cluster on texture that does not repeat between
// views (docs/imaging.md has the figures).
constexpr int kGuidedCols = 32, kGuidedRows = 24;
// The anchors, for the coarse stage, over a coarser one.
constexpr int kAnchorCols = 8, kAnchorRows = 6;

// Up to `count` anchors, spread (SpreadOrder), as sorted indices.
std::vector<int> PickAnchors(const std::vector<cv::KeyPoint>& kps, cv::Size image, int count) {
  std::vector<int> picked = SpreadOrder(kps, image, count, kAnchorCols, kAnchorRows);
  picked.resize(std::min<size_t>(picked.size(), count));
  std::sort(picked.begin(), picked.end());
  return picked;
}

// Fills `f` from the detector's keypoints in a `image`-sized decode
// scaled by (sx, sy) to full resolution: the guided features spread first,
// the anchors the strongest of a coarser grid (the strongest hold across
// scales: Belmonte's fleet flies at several heights).
void Describe(std::vector<cv::KeyPoint> kps, cv::Mat descriptors, cv::Size image,
              const MosaicOptions& options, double sx, double sy, PhotoFeatures* f) {
  StrongestFirst(&kps, &descriptors);
  const std::vector<int> anchors = PickAnchors(kps, image, options.anchor_features);
  const std::vector<int> order = SpreadOrder(kps, image, options.guided_features, kGuidedCols, kGuidedRows);
  Reorder(order, &kps, &descriptors);
  std::vector<int> position(order.size());
  for (size_t k = 0; k < order.size(); ++k) position[order[k]] = static_cast<int>(k);
  f->anchors.clear();
  for (int a : anchors) f->anchors.push_back(position[a]);
  std::sort(f->anchors.begin(), f->anchors.end());
  f->descriptors = descriptors;
  f->strong = std::min(static_cast<int>(kps.size()), options.guided_features);
  f->points.reserve(kps.size());
  for (const cv::KeyPoint& k : kps) {
    f->points.emplace_back(static_cast<float>((k.pt.x + 0.5) * sx), static_cast<float>((k.pt.y + 0.5) * sy));
  }
  f->anchor_descriptors.create(static_cast<int>(f->anchors.size()), descriptors.cols, descriptors.type());
  for (size_t k = 0; k < f->anchors.size(); ++k) {
    descriptors.row(f->anchors[k]).copyTo(f->anchor_descriptors.row(static_cast<int>(k)));
  }
}

// The features of one photo bucketed in square cells, for radius queries.
class PointGrid {
 public:
  PointGrid(const std::vector<cv::Point2f>& points, float cell) : points_(points), cell_(cell) {
    float maxx = 0, maxy = 0;
    for (const cv::Point2f& p : points) {
      maxx = std::max(maxx, p.x);
      maxy = std::max(maxy, p.y);
    }
    cols_ = static_cast<int>(maxx / cell) + 1;
    rows_ = static_cast<int>(maxy / cell) + 1;
    start_.assign(static_cast<size_t>(cols_) * rows_ + 1, 0);
    for (const cv::Point2f& p : points) ++start_[CellOf(p) + 1];
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    index_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < points.size(); ++k) index_[fill[CellOf(points[k])]++] = static_cast<int>(k);
  }
  // Calls f(index) for every point within `cell` of q (and a few farther).
  template <typename F>
  void Near(cv::Point2f q, F f) const {
    const int cx = static_cast<int>(std::floor(q.x / cell_)), cy = static_cast<int>(std::floor(q.y / cell_));
    for (int y = std::max(0, cy - 1); y <= std::min(rows_ - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(cols_ - 1, cx + 1); ++x) {
        const int c = y * cols_ + x;
        for (int k = start_[c]; k < start_[c + 1]; ++k) {
          const cv::Point2f& p = points_[index_[k]];
          if (std::abs(p.x - q.x) <= cell_ && std::abs(p.y - q.y) <= cell_) f(index_[k]);
        }
      }
    }
  }

 private:
  int CellOf(cv::Point2f p) const {
    return std::min(rows_ - 1, std::max(0, static_cast<int>(p.y / cell_))) * cols_ +
           std::min(cols_ - 1, std::max(0, static_cast<int>(p.x / cell_)));
  }
  const std::vector<cv::Point2f>& points_;
  float cell_;
  int cols_ = 1, rows_ = 1;
  std::vector<int> start_, index_;
};

// Ratio-tested matches of every feature of a among the features of b
// within `radius` of where `h` maps it.
// Only the first `count_a` features of a and `count_b` of b take part
// (the strong, spread ones: DetectFeatures orders them so).
__attribute__((target("popcnt"))) std::vector<std::pair<int, int>> GuidedMatches(
    const PhotoFeatures& fa, const PhotoFeatures& fb, const PointGrid& grid, const cv::Matx33d& h,
    double ratio, int count_a, int count_b) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < count_a; ++i) {
    const cv::Point2f p = fa.points[i];
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
    if (!(q[2] > 1e-9)) continue;
    const cv::Point2f at(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
    int best = 1 << 30, second = 1 << 30, best_j = -1;
    grid.Near(at, [&](int j) {
      if (j >= count_b) return;
      const int d = HammingWords(fa.descriptors.ptr<std::uint64_t>(i),
                                 fb.descriptors.ptr<std::uint64_t>(j), fa.descriptors.cols / 8);
      if (d < best) {
        second = best;
        best = d;
        best_j = j;
      } else if (d < second) {
        second = d;
      }
    });
    // With one candidate nearby the geometry is the test, with a bound
    // on the distance (a quarter of the bits) that no chance pair meets.
    if (best_j < 0 || best > fa.descriptors.cols * 2) continue;
    if (second < (1 << 30) && best >= ratio * second) continue;
    out.emplace_back(i, best_j);
  }
  return out;
}

}  // namespace

bool RefitPair(const std::vector<PhotoFeatures>& features, const MosaicOptions& o,
               const std::function<bool(cv::Point2f, cv::Point2f)>& keep, PhotoPair* pair,
               int min_inliers) {
  if (min_inliers <= 0) min_inliers = o.min_inliers;
  const PhotoFeatures& fa = features[pair->a];
  const PhotoFeatures& fb = features[pair->b];
  std::vector<cv::Point2f> pa, pb;
  std::vector<std::pair<int, int>> idx;
  for (auto [i, j] : pair->candidates) {
    if (keep && !keep(fa.points[i], fb.points[j])) continue;
    pa.push_back(fa.points[i]);
    pb.push_back(fb.points[j]);
    idx.emplace_back(i, j);
  }
  pair->matches.clear();
  if (idx.size() < static_cast<size_t>(min_inliers)) return false;
  std::vector<unsigned char> inlier;
  const cv::Mat h = cv::findHomography(pa, pb, cv::USAC_MAGSAC, o.ransac_px, inlier, 2000, 0.999);
  if (h.empty()) return false;
  pair->a_to_b = cv::Matx33d(h);
  if (fa.size.area() > 0 && !PlausibleBetweenNadirPhotos(pair->a_to_b, fa.size.width, fa.size.height)) {
    return false;
  }
  for (size_t k = 0; k < idx.size(); ++k) {
    if (inlier[k]) pair->matches.push_back(idx[k]);
  }
  return static_cast<int>(pair->matches.size()) >= min_inliers;
}

namespace {

// Binary descriptors in two stages: a ratio-tested exhaustive match of the
// anchors (or of every feature, `all_features`) gives a homography, which
// guides the match of every feature; RANSAC again on those.
void MatchTwoStage(const std::vector<PhotoFeatures>& features, const PointGrid& grid_b,
                   const MosaicOptions& o, bool all_features, PhotoPair* pair) {
  const PhotoFeatures& fa = features[pair->a];
  const PhotoFeatures& fb = features[pair->b];
  const Knn2 knn = HammingKnn2(all_features ? fa.descriptors.rowRange(0, fa.strong) : fa.anchor_descriptors,
                               all_features ? fb.descriptors.rowRange(0, fb.strong) : fb.anchor_descriptors);
  pair->candidates.clear();
  for (size_t q = 0; q < knn.size(); ++q) {
    if (knn[q][1].second < 0 || knn[q][0].first >= o.ratio * knn[q][1].first) continue;
    const int i = static_cast<int>(q), j = knn[q][0].second;
    pair->candidates.emplace_back(all_features ? i : fa.anchors[i], all_features ? j : fb.anchors[j]);
  }
  if (!RefitPair(features, o, nullptr, pair, kCoarseInliers)) {
    pair->candidates.clear();
    return;
  }
  const cv::Matx33d coarse = pair->a_to_b;
  pair->candidates = GuidedMatches(fa, fb, grid_b, coarse, o.ratio, fa.strong, fb.strong);
  RefitPair(features, o, nullptr, pair);
  const int all_a = static_cast<int>(fa.points.size()), all_b = static_cast<int>(fb.points.size());
  if (static_cast<int>(pair->matches.size()) >= kEnoughGuidedInliers ||
      (fa.strong >= all_a && fb.strong >= all_b)) {
    return;
  }
  // Few matches among the strongest (bare soil, young crops, a small
  // overlap): every feature of both photos, kept if that ties more.
  PhotoPair wide = *pair;
  wide.a_to_b = coarse;
  wide.candidates = GuidedMatches(fa, fb, grid_b, coarse, o.ratio, all_a, all_b);
  RefitPair(features, o, nullptr, &wide);
  if (wide.matches.size() > pair->matches.size()) *pair = std::move(wide);
}

}  // namespace

int ReducedGrayFlag(int width, int max_width) {
  if (width <= max_width) return cv::IMREAD_GRAYSCALE;
  if (width / 2 <= max_width) return cv::IMREAD_REDUCED_GRAYSCALE_2;
  if (width / 4 <= max_width) return cv::IMREAD_REDUCED_GRAYSCALE_4;
  return cv::IMREAD_REDUCED_GRAYSCALE_8;
}

namespace {

// Features of a photo from its reduced decode `gray`, in full-resolution
// pixels (out->size).
void DetectIn(const cv::Mat& gray, const cv::Ptr<cv::Feature2D>& detector,
              const MosaicOptions& options, PhotoFeatures* out) {
  if (gray.empty()) return;
  const double sx = out->size.width / gray.cols;
  const double sy = out->size.height / gray.rows;
  std::vector<cv::KeyPoint> kps;
  cv::Mat descriptors;
  detector->detectAndCompute(gray, cv::noArray(), kps, descriptors);
  if (options.features == FeatureDetector::kOrb &&
      static_cast<int>(kps.size()) < options.guided_features * 4 / 5) {
    MakeDetector(options, kLowContrastFastThreshold)->detectAndCompute(gray, cv::noArray(), kps, descriptors);
  }
  Describe(std::move(kps), std::move(descriptors), gray.size(), options, sx, sy, out);
}

}  // namespace

PhotoFeatures DetectFeaturesIn(const cv::Mat& gray, cv::Size2d full_size,
                               const MosaicOptions& options) {
  PhotoFeatures f;
  f.size = full_size;
  DetectIn(gray, MakeDetector(options), options, &f);
  return f;
}

std::vector<PhotoFeatures> DetectFeatures(const PhotoSet& set, const MosaicOptions& options) {
  std::vector<PhotoFeatures> out(set.photos.size());
  cv::parallel_for_(
      cv::Range(0, static_cast<int>(set.photos.size())),
      [&](const cv::Range& r) {
        const cv::Ptr<cv::Feature2D> detector = MakeDetector(options);
        for (int i = r.start; i < r.end; ++i) {
          const Photo& p = set.photos[i];
          out[i].size = cv::Size2d(p.width_px, p.height_px);
          const int flag = ReducedGrayFlag(p.width_px, options.feature_width_px);
          const auto t0 = std::chrono::steady_clock::now();
          const cv::Mat gray = DecodeImage(p.path, flag);
          out[i].decode_time_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          DetectIn(gray, detector, options, &out[i]);
        }
      },
      static_cast<double>(set.photos.size()));
  return out;
}

std::vector<std::pair<int, int>> CandidatePairs(const PhotoSet& set, const MosaicOptions& o) {
  std::set<std::pair<int, int>> pairs;
  const int n = static_cast<int>(set.photos.size());
  std::vector<std::vector<std::pair<double, int>>> by_distance(n);
  std::vector<double> nearest;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      by_distance[i].emplace_back(
          (set.photos[i].gps.head<2>() - set.photos[j].gps.head<2>()).norm(), j);
    }
    std::sort(by_distance[i].begin(), by_distance[i].end());
    if (!by_distance[i].empty()) nearest.push_back(by_distance[i].front().first);
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  const double reach = 4.0 * nearest[nearest.size() / 2];
  for (int i = 0; i < n; ++i) {
    // The k nearest geotags: along a flight line these are its neighbours
    // on the line...
    const int k = std::min<int>(o.neighbours, static_cast<int>(by_distance[i].size()));
    for (int m = 0; m < k; ++m) {
      const int j = by_distance[i][m].second;
      pairs.insert({std::min(i, j), std::max(i, j)});
    }
    // ...and the nearest in each of eight directions ties the lines
    // together, within a few photo spacings.
    bool taken[8] = {};
    for (auto [d, j] : by_distance[i]) {
      if (d > reach) break;
      const Eigen::Vector2d v = set.photos[j].gps.head<2>() - set.photos[i].gps.head<2>();
      const int octant = static_cast<int>(std::floor((std::atan2(v.y(), v.x()) + std::numbers::pi) / (std::numbers::pi / 4))) & 7;
      if (taken[octant]) continue;
      taken[octant] = true;
      pairs.insert({std::min(i, j), std::max(i, j)});
    }
  }
  return {pairs.begin(), pairs.end()};
}

std::vector<PhotoPair> MatchPairs(const std::vector<PhotoFeatures>& features,
                                  const std::vector<std::pair<int, int>>& candidates,
                                  const MosaicOptions& o, const ProgressFn& progress) {
  std::vector<PhotoPair> result(candidates.size());
  std::atomic<long long> matched{0};
  const bool binary = (o.features == FeatureDetector::kOrb || o.features == FeatureDetector::kAkaze) &&
                      std::all_of(features.begin(), features.end(), [](const PhotoFeatures& f) {
                        return f.descriptors.empty() || f.descriptors.cols % 8 == 0;
                      });
  std::vector<std::unique_ptr<PointGrid>> grids(features.size());
  if (binary) {
    const float radius = static_cast<float>(kGuideRadius * o.ransac_px);
    cv::parallel_for_(cv::Range(0, static_cast<int>(features.size())), [&](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) {
        grids[i] = std::make_unique<PointGrid>(features[i].points, radius);
      }
    });
  }
  cv::parallel_for_(
      cv::Range(0, static_cast<int>(candidates.size())),
      [&](const cv::Range& r) {
        cv::FlannBasedMatcher matcher;  // float descriptors (SIFT): k-d trees
        for (int c = r.start; c < r.end; ++c) {
          const auto [a, b] = candidates[c];
          PhotoPair& pair = result[c];
          pair.a = a;
          pair.b = b;
          const PhotoFeatures& fa = features[a];
          const PhotoFeatures& fb = features[b];
          if (fa.descriptors.rows < 8 || fb.descriptors.rows < 8) continue;
          if (binary) {
            MatchTwoStage(features, *grids[b], o, false, &pair);
          } else {
            std::vector<std::vector<cv::DMatch>> knn;
            matcher.knnMatch(fa.descriptors, fb.descriptors, knn, 2);
            for (const auto& m : knn) {
              if (m.size() < 2 || m[0].distance >= o.ratio * m[1].distance) continue;
              pair.candidates.emplace_back(m[0].queryIdx, m[0].trainIdx);
            }
            RefitPair(features, o, nullptr, &pair);
          }
          if (progress) progress(++matched, static_cast<long long>(candidates.size()));
        }
      },
      static_cast<double>(candidates.size()));
  // A photo that no pair ties in: its pairs again with every feature in
  // the coarse stage (its overlaps may be too small for the anchors).
  if (binary) {
    auto tied = [&](const PhotoPair& p) { return static_cast<int>(p.matches.size()) >= o.min_inliers; };
    std::vector<int> pairs_of(features.size(), 0);
    for (const PhotoPair& p : result) {
      if (tied(p)) {
        ++pairs_of[p.a];
        ++pairs_of[p.b];
      }
    }
    std::vector<int> retry;
    for (size_t c = 0; c < result.size(); ++c) {
      const PhotoPair& p = result[c];
      if (!tied(p) && p.a >= 0 && (pairs_of[p.a] == 0 || pairs_of[p.b] == 0) &&
          features[p.a].descriptors.rows >= 8 && features[p.b].descriptors.rows >= 8) {
        retry.push_back(static_cast<int>(c));
      }
    }
    cv::parallel_for_(cv::Range(0, static_cast<int>(retry.size())), [&](const cv::Range& r) {
      for (int k = r.start; k < r.end; ++k) {
        PhotoPair& p = result[retry[k]];
        MatchTwoStage(features, *grids[p.b], o, true, &p);
      }
    });
  }
  std::vector<PhotoPair> kept;
  for (PhotoPair& p : result) {
    if (static_cast<int>(p.matches.size()) >= o.min_inliers) kept.push_back(std::move(p));
  }
  return kept;
}

}  // namespace fleetmap::imaging
