#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "imaging/mosaic/compose/lattice.h"
#include "imaging/mosaic/compose/photo_cache.h"
#include "imaging/mosaic/compose/seam_visibility.h"

namespace fleetmap::imaging {

/// One composed output block and what was counted in it.
struct ComposedBlock {
  cv::Mat pixels;  ///< BGRA
  long long inside = 0, covered = 0;  ///< pixels in the area, and of those with data
  std::vector<SeamSample> seams;
  double step_sum = 0;  ///< brightness steps on the seam lines, summed
  long long step_count = 0;
  SeamVisibility visibility;
};

/// One output block: the photos that compose it (PhotosComposing), nearest
/// nadir wins, feathered across seams, exposure-compensated; coverage counts
/// and seam samples.
ComposedBlock ComposeBlock(const BlockContext& ctx, const PhotoSet& set, PhotoCache& cache,
                           const BlockRect& q, const std::vector<int>& photos);

/// Photos outside the largest block are placed by their geotags alone and
/// can be metres off (a fixed wing's photo taken in a bank sees ground far
/// to the side of its geotag): they compose only the ground that no photo
/// of the block sees.
inline constexpr float kOutsideBlockOffsetM = 1e4f;

/// Per photo, what is added to its distance from the nadir: kOutsideBlockOffsetM
/// for the photos of `used` outside the largest block.
std::vector<float> ScoreOffsets(const BundleResult& b, const std::vector<int>& used);

}  // namespace fleetmap::imaging
