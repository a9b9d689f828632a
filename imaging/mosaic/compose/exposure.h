#pragma once
#include <memory>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/compose/ortho_result.h"
#include "imaging/mosaic/compose/vignetting.h"

namespace fleetmap::imaging {

/// What a gain compensator solves from: the photos (their previews), the
/// block, its matched pairs, and each camera's vignetting (removed first).
struct GainInputs {
  const PhotoSet& set;
  const BundleResult& b;
  const std::vector<PhotoPair>& pairs;
  const std::vector<Vignetting>& vignetting;
};

/// Per-photo gains that make overlapping photos agree in brightness and
/// colour, solved by least squares over their overlaps (OpenCV's
/// detail::ExposureCompensator is the model: one interface, a model each).
class GainCompensator {
 public:
  virtual ~GainCompensator() = default;
  virtual std::vector<PhotoGain> Gains(const GainInputs& in) const = 0;
};

/// The compensator of `model` (GainModelNames):
/// - tilt: a level per photo and channel, pulled towards 1, and a plane of
///   luminance across each photo, pulled towards 0, over the matched pairs;
/// - field: the level, then a luminance gain on a lattice over each photo,
///   smooth, over every two photos whose footprints overlap.
std::unique_ptr<GainCompensator> MakeGainCompensator(GainModel model);

}  // namespace fleetmap::imaging
