#include "imaging/mosaic/compose/seam_finder.h"

#include <opencv2/imgproc.hpp>

#include "imaging/mosaic/compose/seam_graph_cut.h"

namespace fleetmap::imaging {
namespace {

class NadirSeamFinder : public SeamFinder {
 public:
  bool NeedsViews() const override { return false; }
  cv::Mat1i Labels(const NodeViews&, const std::vector<int>&, SeamStats*) const override {
    return {};
  }
};

}  // namespace

float SeamFields::ScoreAt(int c, int i, int j, float nadir_m) const {
  if (of.empty() || of[c].score.empty()) return nadir_m;
  const SeamField& f = of[c];
  const int x = i - f.i0, y = j - f.j0;
  if (x < 0 || y < 0 || x >= f.score.cols || y >= f.score.rows) return kFarM;
  return f.score(y, x);
}

cv::Vec3f SeamFields::CorrectionAt(int c, int i, int j) const {
  if (of.empty()) return cv::Vec3f(0, 0, 0);
  const SeamField& f = of[c];
  const int x = i - f.ci0, y = j - f.cj0;
  if (x < 0 || y < 0 || x >= f.correction.cols || y >= f.correction.rows) return cv::Vec3f(0, 0, 0);
  return f.correction(y, x);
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

void ScoresFromLabels(const NodeViews& views, const cv::Mat1i& labels,
                      const std::vector<int>& used, double node_m, SeamFields* fields) {
  fields->of.resize(views.views.size());
  for (int c : used) {
    const NodeView& v = views.views[c];
    SeamField& f = fields->of[c];
    f.i0 = v.i0;
    f.j0 = v.j0;
    cv::Mat1b other(v.colour.rows, v.colour.cols);
    for (int y = 0; y < other.rows; ++y) {
      for (int x = 0; x < other.cols; ++x) other(y, x) = labels(v.j0 + y, v.i0 + x) == c ? 0 : 255;
    }
    if (cv::countNonZero(other) == static_cast<int>(other.total())) {
      f.score = cv::Mat1f(other.size(), SeamFields::kFarM);
      continue;
    }
    cv::Mat1f distance;
    cv::distanceTransform(other, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    f.score = cv::min(distance * node_m, SeamFields::kFarM);
  }
}

}  // namespace fleetmap::imaging
