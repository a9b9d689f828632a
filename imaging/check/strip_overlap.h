#pragma once
#include <optional>
#include <vector>

#include "imaging/check/photo_footprint.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// A run of photos taken one after another along one line.
struct Strip {
  std::vector<int> photos;  ///< in capture order
  double heading_deg = 0.0;  ///< its course, clockwise from north
  double length_m = 0.0;
  /// Overlap of each photo with the next along the strip, as a fraction of
  /// the footprint's length: the median and the least.
  double front_overlap_median = 0.0, front_overlap_min = 0.0;
  /// Overlap with the nearest photo of a strip beside it, as a fraction of
  /// the footprint's width: the median over the photos that have one (NaN
  /// for a lone strip).
  double side_overlap_median = 0.0;
};

/// The strips of `set`, from the photos' capture order and positions: a
/// photo goes on with the strip it continues (within kStripGapFactor times
/// the usual step of its last photo, its course turned by no more than
/// kStripTurnDeg), else starts one; several vehicles' photos, interleaved
/// in time, keep their own strips.
inline constexpr double kStripTurnDeg = 25.0;
inline constexpr double kStripGapFactor = 2.5;
std::vector<Strip> FindStrips(const PhotoSet& set,
                              const std::vector<std::optional<GroundFootprint>>& footprints);

}  // namespace fleetmap::imaging
