#pragma once
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/features/matching.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// A camera's vignetting: brightness V = exp(b1 p + b2 p^2 + b3 p^3) of the
/// centre's, where p is the squared distance from the image centre over
/// the squared half-diagonal (0 at the centre, 1 at the corners).
struct Vignetting {
  double b1 = 0.0, b2 = 0.0, b3 = 0.0;
  int samples = 0;  ///< overlap samples the fit used; 0: none, V = 1
  double Factor(double p) const;
  double Corner() const { return Factor(1.0); }
};

/// p for pixel (u, v) of a camera with these intrinsics.
double RadiusSquaredAt(const Intrinsics& in, double u, double v);

/// The vignetting of each camera (BundleResult::intrinsics), fitted over
/// all the overlaps: a ground point that two registered photos of one
/// camera see has log(I_a / I_b) = log(g_a / g_b) + log V(p_a) - log V(p_b),
/// the gain ratio eliminated per pair; brightness from the photos'
/// previews, two passes of least squares, the second without the samples
/// beyond 2.5 sigma of the first (misregistered texture, moving things).
std::vector<Vignetting> EstimateVignetting(const PhotoSet& set, const BundleResult& b,
                                           const std::vector<PhotoPair>& pairs);

/// 1 / V over p in [0, 1.25], `bins` + 1 entries, for the map's inner loop.
std::vector<float> InverseTable(const Vignetting& v, int bins);

}  // namespace fleetmap::imaging
