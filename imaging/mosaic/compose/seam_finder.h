#pragma once
// Which photo draws each part of the map (OpenCV's detail::SeamFinder is the
// model: one interface, a finder each). A finder labels the map's lattice
// of kGridStep pixels; each photo's score then follows the labels, and a
// ground pixel is drawn by the photo of lowest score that sees it, blended
// with the next within the feather (compose_block.cc).
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/compose/node_views.h"

namespace fleetmap::imaging {

/// Photo c's fields on the map's lattice: node (i, j) of `score` is node
/// (i0 + i, j0 + j) of the map, at map pixel (kGridStep (i0 + i),
/// kGridStep (j0 + j)), in metres so that the feather keeps its width;
/// node (i, j) of `correction` is node (ci0 + i, cj0 + j), the colour the
/// blender adds to the photo's pixels there. Either may be empty.
struct SeamField {
  int i0 = 0, j0 = 0;
  cv::Mat1f score;
  int ci0 = 0, cj0 = 0;
  cv::Mat3f correction;
};

/// Per photo (PhotoSet index), its fields; empty when every pixel keeps its
/// nearest nadir and nothing is added.
struct SeamFields {
  std::vector<SeamField> of;
  /// Where a photo's field does not reach, and the most any node scores.
  static constexpr float kFarM = 1e3f;
  /// Photo c's score at map node (i, j); `nadir_m` when it has no field.
  float ScoreAt(int c, int i, int j, float nadir_m) const;
  /// What is added to photo c's colour at map node (i, j).
  cv::Vec3f CorrectionAt(int c, int i, int j) const;
};

class SeamFinder {
 public:
  virtual ~SeamFinder() = default;
  virtual bool NeedsViews() const = 0;
  /// Which photo of `used` draws each node of the lattice (-1: none), from
  /// the nearest nadir's labelling; empty when each pixel keeps its nearest
  /// nadir.
  virtual cv::Mat1i Labels(const NodeViews& views, const std::vector<int>& used,
                           SeamStats* stats) const = 0;
};

/// The finder of `model` (SeamModelNames):
/// - nadir: each ground pixel from the photo whose nadir is nearest (the
///   seams are a Voronoi diagram of the nadirs);
/// - graphcut: the labelling of the lattice that minimises how far each
///   node is from its photo's nadir plus how much the two photos disagree
///   along the seams (alpha expansion over graph cuts), so that seams run
///   through plain ground and round trees, roofs and vehicles.
std::unique_ptr<SeamFinder> MakeSeamFinder(SeamModel model);

/// Each photo's score that follows `labels`: 0 on the nodes it draws,
/// elsewhere the distance to the nearest of them, metres (nodes `node_m`
/// apart), so that the seams run midway between two photos' nodes.
void ScoresFromLabels(const NodeViews& views, const cv::Mat1i& labels,
                      const std::vector<int>& used, double node_m, SeamFields* fields);

}  // namespace fleetmap::imaging
