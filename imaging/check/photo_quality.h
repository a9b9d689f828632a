#pragma once
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "imaging/check/photo_footprint.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// What a reduced decode of a photo shows.
struct PhotoLook {
  bool decoded = false;
  /// Variance of the Laplacian of the grey image at half the analysis
  /// scale over that at a quarter: a gain, an offset or a share of plain
  /// ground leaves it as it is, blur lowers it.
  double sharpness = 0.0;
  double median_level_dn = 0.0;  ///< grey, 0 to 255
  double clipped_high = 0.0;     ///< fraction of pixels at kClipHighDn or more
  double clipped_low = 0.0;      ///< at kClipLowDn or less
};

inline constexpr int kClipHighDn = 250;
inline constexpr int kClipLowDn = 5;

/// Photos are checked at about this width: the largest JPEG reduction (1,
/// 2, 4 or 8) that keeps them at least this wide.
inline constexpr int kAnalysisWidthPx = 1000;
/// The reduction for a photo `width_px` wide.
int AnalysisReduction(int width_px);

PhotoLook MeasureLook(const cv::Mat& bgr);

/// When a photo is flagged (the defaults are documented in docs/check.md).
struct QualityLimits {
  double blur_ratio = 0.4;          ///< sharpness under this fraction of its neighbours' median
  double max_motion_blur_px = 1.5;  ///< speed x exposure / GSD
  double clipped_fraction = 0.2;    ///< of the pixels, at either end
  double dark_ratio = 0.5;          ///< median level under this fraction of the set's (a stop)
  double bright_ratio = 2.0;
  double max_tilt_deg = 10.0;       ///< optical axis from the vertical
  /// Two photos closer than this fraction of the footprint's short side:
  /// the later one is a duplicate.
  double duplicate_fraction = 0.05;
};

/// Why a photo is flagged: a kind of one word ("blurred", "dark",
/// "bright", "tilted", "motion_blur", "duplicate", "undecodable",
/// "no_footprint") and a sentence with the figures.
struct PhotoFlag {
  std::string kind;
  std::string why;
};

/// One photo's figures against its set, and the reasons it is flagged.
struct PhotoQuality {
  double sharpness_ratio = 1.0;  ///< against the median of its peers (its camera, its scale)
  double level_ratio = 1.0;
  double motion_blur_px = -1.0;  ///< -1: speed or exposure time unknown
  int duplicate_of = -1;         ///< index of the earlier photo it repeats
  std::vector<PhotoFlag> flags;
  bool flagged() const { return !flags.empty(); }
};

/// Judges every photo of `set` by `looks` and `footprints` (nullopt: none).
std::vector<PhotoQuality> JudgeQuality(const PhotoSet& set, const std::vector<PhotoLook>& looks,
                                       const std::vector<std::optional<GroundFootprint>>& footprints,
                                       const QualityLimits& limits);

}  // namespace fleetmap::imaging
