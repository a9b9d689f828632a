#pragma once
#include <utility>
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"

namespace fleetmap::imaging::bundle {

/// A feature followed across photos: its observations and its ground point.
struct Track {
  std::vector<std::pair<int, int>> obs;  // (photo, point)
  double xyz[3];  // the ground point: easting, northing, height above the plane
};

/// Tracks: features linked by matches across photos, each seen at most once
/// per photo, its ground point started from the mean back-projection.
std::vector<Track> BuildTracks(const std::vector<PhotoPair>& pairs,
                               const std::vector<PhotoFeatures>& features, const BundleResult& b,
                               int n);

/// Step 7: the tracks as tie points, for the ground surface: their
/// observations by registered photos, two or more.
void KeepTiePoints(const std::vector<PhotoFeatures>& features, const std::vector<Track>& tracks,
                   BundleResult* b);

}  // namespace fleetmap::imaging::bundle
