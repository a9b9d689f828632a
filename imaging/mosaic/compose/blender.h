#pragma once
// How the photos are blended across the seams (OpenCV's detail::Blender is
// the model: one interface, a blender each). Every blender keeps the
// feather of compose_block.cc; a blender may add to each photo's colour a
// smooth correction on the map's lattice.
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/compose/node_views.h"
#include "imaging/mosaic/compose/seam_finder.h"

namespace fleetmap::imaging {

class Blender {
 public:
  virtual ~Blender() = default;
  virtual bool NeedsViews() const = 0;
  /// Sets the corrections of `fields` for the photos of `used`, the
  /// lattice labelled with the photo drawing each node.
  virtual void Corrections(const NodeViews& views, const cv::Mat1i& labels,
                           const std::vector<int>& used, SeamFields* fields) const = 0;
};

/// The blender of `model` (BlendModelNames):
/// - feather: the two photos mixed linearly over `feather_m` across a seam;
/// - twoband: besides, the photos' low frequencies (Gaussian, σ 4 lattice
///   nodes) blended over a wide band by their labels' blurred masks, as
///   the lowest band of Burt and Adelson's pyramid, the detail from one
///   photo: a brightness difference between two photos spreads over metres
///   instead of stepping at the seam.
std::unique_ptr<Blender> MakeBlender(BlendModel model);

}  // namespace fleetmap::imaging
