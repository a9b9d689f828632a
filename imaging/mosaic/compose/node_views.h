#pragma once
// What each photo shows at the nodes of the map's lattice of kGridStep
// pixels, at low resolution: what the seam finder and the blender decide
// from, before any block is composed.
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "imaging/mosaic/compose/lattice.h"

namespace fleetmap::imaging {

/// Photo c's view of the lattice nodes in its box: the corrected colour
/// (vignetting and gains) at each, NaN where it does not see the node, and
/// the tangent of the node's angle from its nadir (with the score offset,
/// so that a photo outside the block is far).
struct NodeView {
  int i0 = 0, j0 = 0;  ///< the box's first node, in the map's lattice
  cv::Mat3f colour;
  cv::Mat1f tan;

  /// The colour at map node (i, j), or nullptr where the photo does not see it.
  const cv::Vec3f* At(int i, int j) const {
    const int x = i - i0, y = j - j0;
    if (x < 0 || y < 0 || x >= colour.cols || y >= colour.rows) return nullptr;
    const cv::Vec3f& c = colour(y, x);
    return std::isnan(c[0]) ? nullptr : &c;
  }
  float TanAt(int i, int j) const { return tan(j - j0, i - i0); }
};

/// The map's lattice: every used photo's view, and each node labelled with
/// the photo of least tangent that sees it (the nearest nadir; -1: none).
struct NodeViews {
  int nodes_x = 0, nodes_y = 0;
  std::vector<NodeView> views;  ///< by photo (PhotoSet index); empty for the unused
  cv::Mat1i nadir_label;
  /// By photo: outside the largest block, placed by its geotags alone.
  std::vector<bool> outside_block;
};

/// The views of ctx.used's photos, from decodes reduced so that a pixel is
/// about half a lattice cell on the ground (libjpeg's DCT scaling makes
/// them fast), in parallel.
NodeViews SampleNodeViews(const BlockContext& ctx, const PhotoSet& set);

}  // namespace fleetmap::imaging
