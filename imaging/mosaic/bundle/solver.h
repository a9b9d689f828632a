#pragma once
#include <array>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/bundle/tracks.h"

namespace fleetmap::imaging::bundle {

/// Two Ceres passes: all observations, then without those beyond 4 px.
/// The tie points on the plane, or with `free_heights` each at its own
/// height (pulled towards the plane by PointHeightPrior).
void Solve(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
           const MosaicOptions& o, bool free_heights, std::vector<Track>* tracks,
           std::vector<std::array<double, 3>>* intrinsics, BundleResult* result);

/// The tie points off the plane: the block adjusted once more from the
/// plane's solution with each point's height free, kept when its error per
/// degree of freedom (a free height fits some of the points' noise too) is
/// at most kFreeHeightsBetter of the plane's: relief the plane cannot hold
/// otherwise bends the poses, and a flat field keeps the plane.
void FreeTheHeights(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
                    const MosaicOptions& o, std::vector<Track>* tracks,
                    std::vector<std::array<double, 3>>* intr, BundleResult* b);

}  // namespace fleetmap::imaging::bundle
