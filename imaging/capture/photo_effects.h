#pragma once
#include <cstdint>
#include <opencv2/core.hpp>

#include "imaging/imaging_options.h"

namespace fleetmap::imaging {

/// What differs from one shot to the next: exposure, white balance and the
/// sensor noise's seed.
struct ShotVariation {
  double exposure_gain = 1.0;
  cv::Vec3d white_balance{1.0, 1.0, 1.0};  ///< B, G, R gains
  std::uint64_t noise_seed = 1;
};

/// A random variation drawn from the options' sigmas (seeded).
ShotVariation DrawVariation(const CaptureOptions& options, std::uint64_t seed);

/// Turns the scene `bgr` (CV_8UC3, what the lens sees) into what the
/// camera records: vignetting (brightness falls by `options.vignetting` at
/// the corners, as cos^4 of the field angle approximates), exposure and
/// white-balance gains, linear motion blur of `blur_px` (x, y) pixels during
/// the exposure, read and photon noise, quantisation.
void ApplyCameraEffects(const CaptureOptions& options, const ShotVariation& variation,
                        cv::Vec2d blur_px, cv::Mat* bgr);

}  // namespace fleetmap::imaging
