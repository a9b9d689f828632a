#pragma once
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/compose/ortho_result.h"
#include "imaging/mosaic/compose/vignetting.h"

namespace fleetmap::imaging {

/// Per-photo gains that make overlapping photos agree in brightness and
/// colour: least squares over samples of the pairs' overlaps (after the
/// vignetting), the level pulled towards 1 and the tilts towards 0.
std::vector<PhotoGain> ExposureGains(const PhotoSet& set, const BundleResult& b,
                                     const std::vector<PhotoPair>& pairs,
                                     const std::vector<Vignetting>& vignetting);

}  // namespace fleetmap::imaging
