#pragma once
#include <vector>

#include "imaging/mosaic/features/matching.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// What matching the photos' reduced decodes with their neighbours' says
/// of each: the heading its image shows against its GPS baselines and its
/// height above the ground from the image scale (NaN where no pair says).
struct Registration {
  std::vector<double> heading_deg;  ///< clockwise from north, the image top
  std::vector<double> height_m;
  int pairs = 0;
  double time_s = 0.0;
};

/// The mosaic's options for a check's quick match: fewer features, as the
/// headings need only a few good pairs a photo.
MosaicOptions QuickMatchOptions();

/// Matches each photo with its neighbours by geotag (the mosaic's
/// candidate pairs and two-stage match).
Registration RegisterPhotos(const PhotoSet& set, const std::vector<PhotoFeatures>& features);

}  // namespace fleetmap::imaging
