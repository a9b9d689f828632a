#include "imaging/mosaic/compose/seam_finder.h"

#include "imaging/mosaic/compose/seam_graph_cut.h"

namespace fleetmap::imaging {
namespace {

class NadirSeamFinder : public SeamFinder {
 public:
  SeamFields Find(const BlockContext&, const PhotoSet&, SeamStats*) const override { return {}; }
};

}  // namespace

float SeamFields::ScoreAt(int c, int i, int j, float nadir_m) const {
  if (of.empty()) return nadir_m;
  const SeamField& f = of[c];
  const int x = i - f.i0, y = j - f.j0;
  if (x < 0 || y < 0 || x >= f.score.cols || y >= f.score.rows) return kFarM;
  return f.score(y, x);
}

std::unique_ptr<SeamFinder> MakeSeamFinder(SeamModel model) {
  switch (model) {
    case SeamModel::kNadir:
      return std::make_unique<NadirSeamFinder>();
    case SeamModel::kGraphCut:
      return MakeGraphCutSeamFinder();
  }
  return nullptr;
}

}  // namespace fleetmap::imaging
