#pragma once
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/photo_set.h"
#include "core/progress.h"

namespace fleetmap::imaging {

/// Keypoints of one photo in full-resolution pixel coordinates (from the
/// image's top-left corner; the first pixel's centre is at 0.5, 0.5).
struct PhotoFeatures {
  std::vector<cv::Point2f> points;  ///< the `strong` first, then the strongest of the rest
  cv::Mat descriptors;
  /// The first `strong` points, the strongest of each cell of a grid over
  /// the photo, are matched in the guided
  /// stage; the rest too in pairs with few matches among those.
  int strong = 0;
  /// The strongest features, spread over the photo in a grid, for the
  /// coarse stage of matching: their indices into `points` and their
  /// descriptors' rows.
  std::vector<int> anchors;
  cv::Mat anchor_descriptors;
  cv::Size2d size;  ///< the photo's full-resolution size, px
  double decode_time_s = 0.0;
};

/// Two photos that see the same ground: their inlier matches (indices into
/// each photo's points) and the RANSAC homography from the first to the
/// second (full-resolution pixels).
struct PhotoPair {
  int a = -1, b = -1;
  std::vector<std::pair<int, int>> matches;
  cv::Matx33d a_to_b = cv::Matx33d::eye();
  std::vector<std::pair<int, int>> candidates;  ///< after the ratio test, before RANSAC
};

/// The JPEG decoder's flag for a grayscale decode reduced (by 1/2, 1/4 or
/// 1/8) to a width of at most `max_width`.
int ReducedGrayFlag(int width, int max_width);

/// Detects features in every photo (decoded at a reduced size for speed:
/// the JPEG decoder's 1/2, 1/4 or 1/8 scaling, so that the width is at most
/// `options.feature_width_px`), in parallel.
std::vector<PhotoFeatures> DetectFeatures(const PhotoSet& set, const MosaicOptions& options);

/// The features of one photo from a reduced decode `gray` of it, in the
/// pixels of its `full_size`.
PhotoFeatures DetectFeaturesIn(const cv::Mat& gray, cv::Size2d full_size,
                               const MosaicOptions& options);

/// Pairs to match, never all N^2: each photo with its `options.neighbours`
/// nearest geotags and with the nearest one in each of eight directions
/// within four times the median photo spacing (so that flight lines are
/// tied together). Sorted, without duplicates.
std::vector<std::pair<int, int>> CandidatePairs(const PhotoSet& set, const MosaicOptions& options);

/// Matches the candidate pairs in parallel; pairs with fewer than
/// `options.min_inliers` inliers are dropped. Binary descriptors (ORB,
/// AKAZE) are matched in two stages: the anchors exhaustively (ratio test,
/// RANSAC homography), then every feature only against the features of the
/// other photo within a few pixels of where that homography puts it (ratio
/// test among those), and RANSAC again. A pair whose anchors do not agree
/// on a homography does not overlap and costs only the first stage. The
/// pairs of a photo that no pair ties in are matched again with every
/// feature in the first stage. SIFT is matched exhaustively through FLANN.
std::vector<PhotoPair> MatchPairs(const std::vector<PhotoFeatures>& features,
                                  const std::vector<std::pair<int, int>>& candidates,
                                  const MosaicOptions& options, const ProgressFn& progress = {});

/// Fits the homography of `pair` again on the candidate matches that
/// `keep` accepts (a's point, b's point); false when fewer than
/// `min_inliers` (0: `options.min_inliers`) survive, or when the
/// homography could not map one nadir photo onto another
/// (PlausibleBetweenNadirPhotos), and then `pair->matches` is empty.
bool RefitPair(const std::vector<PhotoFeatures>& features, const MosaicOptions& options,
               const std::function<bool(cv::Point2f, cv::Point2f)>& keep, PhotoPair* pair,
               int min_inliers = 0);

}  // namespace fleetmap::imaging
