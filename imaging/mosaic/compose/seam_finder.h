#pragma once
// Which photo draws each part of the map (OpenCV's detail::SeamFinder is the
// model: one interface, a finder each). A finder gives each photo a score
// on the map's lattice of kGridStep pixels; a ground pixel is drawn by the
// photo of lowest score that sees it, blended with the next within the
// feather (compose_block.cc).
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/compose/lattice.h"

namespace fleetmap::imaging {

/// Photo c's scores on the map's lattice: node (i, j) of `score` is node
/// (i0 + i, j0 + j) of the map, at map pixel (kGridStep (i0 + i),
/// kGridStep (j0 + j)); metres, so that the feather keeps its width.
struct SeamField {
  int i0 = 0, j0 = 0;
  cv::Mat1f score;
};

/// Per photo (PhotoSet index), its field; empty when the finder keeps the
/// nearest nadir (the score is then the distance from it).
struct SeamFields {
  std::vector<SeamField> of;
  /// Where a photo's field does not reach, and the most any node scores.
  static constexpr float kFarM = 1e3f;
  /// Photo c's score at map node (i, j); `nadir_m` when there are no fields.
  float ScoreAt(int c, int i, int j, float nadir_m) const;
};

class SeamFinder {
 public:
  virtual ~SeamFinder() = default;
  /// The fields for the photos of `ctx.used` (ctx.seams is not read).
  virtual SeamFields Find(const BlockContext& ctx, const PhotoSet& set, SeamStats* stats) const = 0;
};

/// The finder of `model` (SeamModelNames):
/// - nadir: each ground pixel from the photo whose nadir is nearest (the
///   seams are a Voronoi diagram of the nadirs);
/// - graphcut: the labelling of the lattice that minimises how far each
///   node is from its photo's nadir plus how much the two photos disagree
///   along the seams (alpha expansion over graph cuts), so that seams run
///   through plain ground and round trees, roofs and vehicles.
std::unique_ptr<SeamFinder> MakeSeamFinder(SeamModel model);

}  // namespace fleetmap::imaging
