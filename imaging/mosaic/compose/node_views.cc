#include "imaging/mosaic/compose/node_views.h"

#include <algorithm>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {
namespace {

// The decode of photo c whose pixels are about half a lattice cell on the
// ground, and its reduction.
cv::Mat ReducedDecode(const BlockContext& ctx, const PhotoSet& set, int c, int* scale) {
  const CameraEstimate& cam = ctx.b.cameras[c];
  const Intrinsics& in = ctx.b.intrinsics[cam.intrinsics];
  const double photo_gsd_m = std::max(1e-6, (cam.center.z() - ctx.b.ground_z_m) / in.f);
  const double photo_px_a_node = kGridStep * ctx.ortho.gsd_m / photo_gsd_m;
  const std::pair<int, int> reductions[] = {
      {8, cv::IMREAD_REDUCED_COLOR_8}, {4, cv::IMREAD_REDUCED_COLOR_4}, {2, cv::IMREAD_REDUCED_COLOR_2}};
  for (const auto& [k, flag] : reductions) {
    if (k <= photo_px_a_node / 2) {
      *scale = k;
      return DecodeImage(set.photos[c].path, flag);
    }
  }
  *scale = 1;
  return DecodeImage(set.photos[c].path, cv::IMREAD_COLOR);
}

// The lattice nodes (first and last, inclusive) that photo c's footprint
// covers, within the map's.
BlockRect NodeBox(const BlockContext& ctx, int c, int nodes_x, int nodes_y) {
  const FootprintBox& f = ctx.foot[c];
  const double node_m = kGridStep * ctx.ortho.gsd_m;
  auto node = [](double at, int n) { return std::clamp(static_cast<int>(at), 0, n - 1); };
  const int i0 = node(std::floor((f.minx - ctx.ortho.origin_x) / node_m), nodes_x);
  const int i1 = node(std::ceil((f.maxx - ctx.ortho.origin_x) / node_m), nodes_x);
  const int j0 = node(std::floor((ctx.ortho.origin_y - f.maxy) / node_m), nodes_y);
  const int j1 = node(std::ceil((ctx.ortho.origin_y - f.miny) / node_m), nodes_y);
  return {i0, j0, i1 - i0 + 1, j1 - j0 + 1};
}

NodeView ViewOf(const BlockContext& ctx, const PhotoSet& set, int c, int nodes_x, int nodes_y) {
  const BlockRect box = NodeBox(ctx, c, nodes_x, nodes_y);
  const BlockRect q{box.x * kGridStep, box.y * kGridStep, (box.width - 1) * kGridStep,
                    (box.height - 1) * kGridStep};
  Candidate cd = Lattices(ctx, set, q, {c}).front();
  AttachCorrections(ctx, &cd);
  int scale = 1;
  const cv::Mat image = ReducedDecode(ctx, set, c, &scale);
  const CameraEstimate& cam = ctx.b.cameras[c];
  const float height_m = static_cast<float>(std::max(1.0, cam.center.z() - ctx.b.ground_z_m));
  NodeView view;
  view.i0 = box.x;
  view.j0 = box.y;
  view.colour.create(box.height, box.width);
  view.colour.setTo(cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  view.tan.create(box.height, box.width);
  view.tan.setTo(0);
  if (image.empty()) return view;
  for (int j = 0; j < box.height; ++j) {
    for (int i = 0; i < box.width; ++i) {
      const float u = cd.u.at<float>(j, i), v = cd.v.at<float>(j, i);
      if (u < 1.0f || v < 1.0f || u > cd.cols - 1.0f || v > cd.rows - 1.0f) continue;
      if (!CorrectedColour(cd, image, static_cast<float>(scale), u, v, &view.colour(j, i))) continue;
      view.tan(j, i) = cd.score.at<float>(j, i) / height_m;
    }
  }
  return view;
}

}  // namespace

NodeViews SampleNodeViews(const BlockContext& ctx, const PhotoSet& set) {
  NodeViews l;
  l.nodes_x = ctx.ortho.width_px / kGridStep + 2;
  l.nodes_y = ctx.ortho.height_px / kGridStep + 2;
  l.views.resize(set.photos.size());
  l.outside_block.resize(set.photos.size());
  for (int c : ctx.used) l.outside_block[c] = ctx.score_offset[c] > 0;
  cv::parallel_for_(cv::Range(0, static_cast<int>(ctx.used.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      l.views[ctx.used[k]] = ViewOf(ctx, set, ctx.used[k], l.nodes_x, l.nodes_y);
    }
  });
  l.nadir_label.create(l.nodes_y, l.nodes_x);
  l.nadir_label.setTo(-1);
  cv::Mat1f best(l.nodes_y, l.nodes_x, std::numeric_limits<float>::max());
  for (int c : ctx.used) {
    const NodeView& v = l.views[c];
    for (int y = 0; y < v.colour.rows; ++y) {
      for (int x = 0; x < v.colour.cols; ++x) {
        if (std::isnan(v.colour(y, x)[0]) || v.tan(y, x) >= best(v.j0 + y, v.i0 + x)) continue;
        best(v.j0 + y, v.i0 + x) = v.tan(y, x);
        l.nadir_label(v.j0 + y, v.i0 + x) = c;
      }
    }
  }
  return l;
}

}  // namespace fleetmap::imaging
