#pragma once
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/bundle/ground_surface.h"
#include "imaging/imaging_options.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// What the seam tie points added.
struct SeamTies {
  int tried = 0;   ///< seam points measured
  int added = 0;   ///< of them, tied: both views agreed
  double time_s = 0.0;
  /// The block adjusted again with them (AdjustOverTiePoints): all tie
  /// points' reprojection RMS, px, and its time.
  double adjusted_rms_px = 0.0;
  double adjust_s = 0.0;
};

/// Tie points where the map's seams will be: along the line halfway
/// between two registered photos' nadirs, where they are the two nearest
/// (the ortho's Voronoi seams), every `options.seam_tie_step_m`. At each,
/// the two photos' views (decoded at the features' reduced size, the
/// second warped onto the first by the adjusted cameras over `ground`, or
/// the plane when null) are phase-correlated (PhaseShift), again around
/// each correction up to 5 times; kept when the last correction is under
/// 0.2 px with a peak of 0.3 or more. Photos of the largest group only.
/// Appended to `b->tie_points`, for the ground surface: the
/// ORB tie points are sparse on bare soil, and a height error of 5 cm
/// moves two photos' views of a seam by a pixel.
SeamTies AddSeamTiePoints(const PhotoSet& set, const GroundSurface* ground,
                          const MosaicOptions& options, BundleResult* b);

}  // namespace fleetmap::imaging
