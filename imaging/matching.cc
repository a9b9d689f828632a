#include "imaging/matching.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgcodecs.hpp>
#include <array>
#include <atomic>
#include <cstdint>
#include <set>

namespace fleetmap::imaging {
namespace {

cv::Ptr<cv::Feature2D> MakeDetector(const MosaicOptions& o) {
  if (o.features == "orb") {
    auto orb = cv::ORB::create(o.max_features, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 10);
    return orb;
  }
  if (o.features == "akaze") return cv::AKAZE::create();
  return cv::SIFT::create(o.max_features);
}

// The JPEG decoder's reduced-size flag for a width of at most `max_width`.
int ReducedFlag(int width, int max_width, double* scale) {
  if (width <= max_width) {
    *scale = 1.0;
    return cv::IMREAD_GRAYSCALE;
  }
  if (width / 2 <= max_width) {
    *scale = 0.5;
    return cv::IMREAD_REDUCED_GRAYSCALE_2;
  }
  if (width / 4 <= max_width) {
    *scale = 0.25;
    return cv::IMREAD_REDUCED_GRAYSCALE_4;
  }
  *scale = 0.125;
  return cv::IMREAD_REDUCED_GRAYSCALE_8;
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
      const auto* qb = b.ptr<std::uint64_t>(j);
      int d = 0;
      for (int w = 0; w < words; ++w) d += __builtin_popcountll(qa[w] ^ qb[w]);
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

}  // namespace

bool RefitPair(const std::vector<PhotoFeatures>& features, const MosaicOptions& o,
               const std::function<bool(cv::Point2f, cv::Point2f)>& keep, PhotoPair* pair) {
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
  if (idx.size() < static_cast<size_t>(o.min_inliers)) return false;
  std::vector<unsigned char> inlier;
  const cv::Mat h = cv::findHomography(pa, pb, cv::USAC_MAGSAC, o.ransac_px, inlier, 2000, 0.999);
  if (h.empty()) return false;
  pair->a_to_b = cv::Matx33d(h);
  for (size_t k = 0; k < idx.size(); ++k) {
    if (inlier[k]) pair->matches.push_back(idx[k]);
  }
  return static_cast<int>(pair->matches.size()) >= o.min_inliers;
}

std::vector<PhotoFeatures> DetectFeatures(const PhotoSet& set, const MosaicOptions& options) {
  std::vector<PhotoFeatures> out(set.photos.size());
  cv::parallel_for_(
      cv::Range(0, static_cast<int>(set.photos.size())),
      [&](const cv::Range& r) {
        const cv::Ptr<cv::Feature2D> detector = MakeDetector(options);
        for (int i = r.start; i < r.end; ++i) {
          const Photo& p = set.photos[i];
          double scale = 1.0;
          const int flag = ReducedFlag(p.width_px, options.feature_width_px, &scale);
          const auto t0 = std::chrono::steady_clock::now();
          const cv::Mat gray = cv::imread(p.path.string(), flag);
          out[i].decode_time_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (gray.empty()) continue;
          const double sx = static_cast<double>(p.width_px) / gray.cols;
          const double sy = static_cast<double>(p.height_px) / gray.rows;
          std::vector<cv::KeyPoint> kps;
          detector->detectAndCompute(gray, cv::noArray(), kps, out[i].descriptors);
          out[i].points.reserve(kps.size());
          for (const cv::KeyPoint& k : kps) {
            out[i].points.emplace_back(static_cast<float>((k.pt.x + 0.5) * sx),
                                       static_cast<float>((k.pt.y + 0.5) * sy));
          }
          (void)scale;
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
      const int octant = static_cast<int>(std::floor((std::atan2(v.y(), v.x()) + M_PI) / (M_PI / 4))) & 7;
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
  const bool binary = o.features == "orb" || o.features == "akaze";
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
          std::vector<std::pair<int, int>> idx;
          if (binary && fa.descriptors.cols % 8 == 0) {
            const Knn2 knn = HammingKnn2(fa.descriptors, fb.descriptors);
            for (size_t q = 0; q < knn.size(); ++q) {
              if (knn[q][1].second < 0 || knn[q][0].first >= o.ratio * knn[q][1].first) continue;
              idx.emplace_back(static_cast<int>(q), knn[q][0].second);
            }
          } else {
            std::vector<std::vector<cv::DMatch>> knn;
            matcher.knnMatch(fa.descriptors, fb.descriptors, knn, 2);
            for (const auto& m : knn) {
              if (m.size() < 2 || m[0].distance >= o.ratio * m[1].distance) continue;
              idx.emplace_back(m[0].queryIdx, m[0].trainIdx);
            }
          }
          pair.candidates = idx;
          RefitPair(features, o, nullptr, &pair);
          if (progress) progress(++matched, static_cast<long long>(candidates.size()));
        }
      },
      static_cast<double>(candidates.size()));
  std::vector<PhotoPair> kept;
  for (PhotoPair& p : result) {
    if (static_cast<int>(p.matches.size()) >= o.min_inliers) kept.push_back(std::move(p));
  }
  return kept;
}

}  // namespace fleetmap::imaging
