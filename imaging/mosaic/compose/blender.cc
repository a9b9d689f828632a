#include "imaging/mosaic/compose/blender.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {
namespace {

// The low band's Gaussian, in lattice nodes (16 px each): 64 px.
constexpr double kLowBandSigmaNodes = 4.0;
// A photo's correction is kept this many nodes round the nodes it draws,
// where the pixel-exact seams and the feather may still take it.
constexpr int kCorrectionMarginNodes = 2;

class FeatherBlender : public Blender {
 public:
  bool NeedsViews() const override { return false; }
  void Corrections(const NodeViews&, const cv::Mat1i&, const std::vector<int>&,
                   SeamFields*) const override {}
};

// A photo's low band over its box: its colour blurred where it sees (a
// normalised convolution), and its label's mask blurred.
struct LowBand {
  cv::Mat3f colour;
  cv::Mat1f weight;
};

LowBand LowBandOf(const NodeView& v, const cv::Mat1i& labels, int c) {
  const cv::Size size(v.colour.cols, v.colour.rows);
  cv::Mat3f colour(size, cv::Vec3f(0, 0, 0));
  cv::Mat1f seen(size, 0.0f), mask(size, 0.0f);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      if (std::isnan(v.colour(y, x)[0])) continue;
      colour(y, x) = v.colour(y, x);
      seen(y, x) = 1;
      mask(y, x) = labels(v.j0 + y, v.i0 + x) == c ? 1.0f : 0.0f;
    }
  }
  const double s = kLowBandSigmaNodes;
  cv::GaussianBlur(colour, colour, cv::Size(), s, s, cv::BORDER_CONSTANT);
  cv::GaussianBlur(seen, seen, cv::Size(), s, s, cv::BORDER_CONSTANT);
  cv::GaussianBlur(mask, mask, cv::Size(), s, s, cv::BORDER_CONSTANT);
  LowBand band{colour, mask};
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const bool valid = !std::isnan(v.colour(y, x)[0]) && seen(y, x) > 1e-3f;
      band.colour(y, x) = valid ? band.colour(y, x) / seen(y, x) : cv::Vec3f(0, 0, 0);
      if (!valid) band.weight(y, x) = 0;
    }
  }
  return band;
}

// The nodes photo c draws, widened by the margin, within its box; empty
// when it draws none.
cv::Rect DrawnBox(const NodeView& v, const cv::Mat1i& labels, int c) {
  int x0 = v.colour.cols, y0 = v.colour.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < v.colour.rows; ++y) {
    for (int x = 0; x < v.colour.cols; ++x) {
      if (labels(v.j0 + y, v.i0 + x) != c) continue;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) return {};
  const int m = kCorrectionMarginNodes;
  return cv::Rect(cv::Point(x0 - m, y0 - m), cv::Point(x1 + m + 1, y1 + m + 1)) &
         cv::Rect(0, 0, v.colour.cols, v.colour.rows);
}

// Over the map's lattice, the sum of the photos' low bands weighted by
// their blurred masks, and of the weights; of the block's photos only, or
// of all.
struct LowBands {
  cv::Mat3f sum;
  cv::Mat1f weight;
};

LowBands Accumulate(const NodeViews& views, const std::vector<LowBand>& bands,
                    const std::vector<int>& used, bool block_only) {
  LowBands l{cv::Mat3f(views.nodes_y, views.nodes_x, cv::Vec3f(0, 0, 0)),
             cv::Mat1f(views.nodes_y, views.nodes_x, 0.0f)};
  for (int c : used) {
    if (block_only && views.outside_block[c]) continue;
    const NodeView& v = views.views[c];
    const cv::Rect at(v.i0, v.j0, v.colour.cols, v.colour.rows);
    cv::Mat3f w3;
    cv::merge(std::vector<cv::Mat>{bands[c].weight, bands[c].weight, bands[c].weight}, w3);
    cv::Mat3f sum_at = l.sum(at), product = bands[c].colour.mul(w3);
    sum_at += product;
    cv::Mat1f weight_at = l.weight(at);
    weight_at += bands[c].weight;
  }
  return l;
}

class TwoBandBlender : public Blender {
 public:
  bool NeedsViews() const override { return true; }
  void Corrections(const NodeViews& views, const cv::Mat1i& labels, const std::vector<int>& used,
                   SeamFields* fields) const override {
    std::vector<LowBand> bands(views.views.size());
    cv::parallel_for_(cv::Range(0, static_cast<int>(used.size())), [&](const cv::Range& r) {
      for (int k = r.start; k < r.end; ++k) bands[used[k]] = LowBandOf(views.views[used[k]], labels, used[k]);
    });
    // The map's low band: every photo's, weighted by its blurred mask; the
    // block's photos blend only among themselves, so that a photo placed
    // by its geotags alone, metres off, does not tint them.
    LowBands block = Accumulate(views, bands, used, true);
    LowBands all = Accumulate(views, bands, used, false);
    fields->of.resize(views.views.size());
    for (int c : used) {
      const NodeView& v = views.views[c];
      const cv::Rect drawn = DrawnBox(v, labels, c);
      SeamField& f = fields->of[c];
      f.ci0 = v.i0 + drawn.x;
      f.cj0 = v.j0 + drawn.y;
      f.correction = cv::Mat3f(drawn.size(), cv::Vec3f(0, 0, 0));
      for (int y = 0; y < drawn.height; ++y) {
        for (int x = 0; x < drawn.width; ++x) {
          const int bx = drawn.x + x, by = drawn.y + y;
          const LowBands& l = views.outside_block[c] ? all : block;
          const float w = l.weight(f.cj0 + y, f.ci0 + x);
          if (std::isnan(v.colour(by, bx)[0]) || w <= 1e-3f) continue;
          f.correction(y, x) = l.sum(f.cj0 + y, f.ci0 + x) / w - bands[c].colour(by, bx);
        }
      }
    }
  }
};

}  // namespace

std::unique_ptr<Blender> MakeBlender(BlendModel model) {
  switch (model) {
    case BlendModel::kFeather:
      return std::make_unique<FeatherBlender>();
    case BlendModel::kTwoBand:
      return std::make_unique<TwoBandBlender>();
  }
  return nullptr;
}

}  // namespace fleetmap::imaging
