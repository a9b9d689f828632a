#pragma once
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/bundle/bundle_adjust.h"

namespace fleetmap::imaging::bundle {

/// A pair's median transfer error over the adjusted block's ground plane
/// beyond this, in photos of kReferenceDiagonalPx and in proportion in
/// larger ones, is a wrong pair: relief, trees and houses off the plane
/// shift a right pair's points by a share of the photo's size, not by a
/// fixed number of pixels (docs/imaging.md, the bundle adjustment).
constexpr double kPairErrorPx = 3.0;
constexpr double kReferenceDiagonalPx = 1600.0;

/// How many times a photo's diagonal is kReferenceDiagonalPx's, at least 1:
/// what the pixel limits above grow by.
double SizeFactor(const Photo& p);

/// Median distance, in b's pixels, between b's points and a's points carried
/// through the ground plane by the adjusted cameras (`view`: the block with
/// the adjusted intrinsics).
double PairMedianError(const PhotoPair& pr, const std::vector<PhotoFeatures>& features,
                       const BundleResult& view);

/// Step 4: pairs that disagree with the geotags (the centre of a, mapped to
/// b by the matches, against where the geotags put it) are fitted again on
/// the candidate matches that agree with the geotags, and dropped when too
/// few do: repeated vine rows can fool RANSAC by a row or more. Then the
/// pairs that break loops of three.
std::vector<PhotoPair> CheckAgainstGeotags(const PhotoSet& set,
                                           const std::vector<PhotoFeatures>& features,
                                           const MosaicOptions& o, std::vector<PhotoPair> pairs,
                                           BundleResult* result);

}  // namespace fleetmap::imaging::bundle
