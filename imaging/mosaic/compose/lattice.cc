#include "imaging/mosaic/compose/lattice.h"

#include "imaging/mosaic/compose/seam_finder.h"

#include <algorithm>
#include <cmath>

namespace fleetmap::imaging {
namespace {

// Where photo c's pixels fall over block q (its corner on a node of the
// map's lattice), on a gw x gh lattice of kGridStep pixels; the size is
// the photo header's until the image is decoded.
Candidate LatticeOf(const BlockContext& ctx, const PhotoSet& set, int c, const BlockRect& q,
                    int gw, int gh) {
  const double x0 = ctx.ortho.origin_x + q.x * ctx.ortho.gsd_m;
  const double y0 = ctx.ortho.origin_y - q.y * ctx.ortho.gsd_m;
  const int i0 = q.x / kGridStep, j0 = q.y / kGridStep;  // its first node, in the map's lattice
  const BundleResult& b = ctx.b;
  const double gsd = ctx.ortho.gsd_m;
  Candidate cd;
  cd.c = c;
  cd.cols = static_cast<float>(set.photos[c].width_px);
  cd.rows = static_cast<float>(set.photos[c].height_px);
  cd.u.create(gh, gw, CV_32F);
  cd.v.create(gh, gw, CV_32F);
  cd.score.create(gh, gw, CV_32F);
  const bool corrected = ctx.seams && !ctx.seams->of.empty() && !ctx.seams->of[c].correction.empty();
  if (corrected) cd.correction.create(gh, gw, CV_32FC3);
  for (int j = 0; j < gh; ++j) {
    for (int i = 0; i < gw; ++i) {
      const double x = x0 + (i * kGridStep + 0.5) * gsd, y = y0 - (j * kGridStep + 0.5) * gsd;
      double u = -1e6, v = -1e6;
      ProjectPoint(b, c, Eigen::Vector3d(x, y, ctx.ground ? ctx.ground->HeightAt(x, y) : b.ground_z_m),
                   &u, &v);
      cd.u.at<float>(j, i) = static_cast<float>(u);
      cd.v.at<float>(j, i) = static_cast<float>(v);
      const float nadir_m =
          static_cast<float>(std::hypot(x - b.cameras[c].center.x(), y - b.cameras[c].center.y()));
      cd.score.at<float>(j, i) =
          (ctx.seams ? ctx.seams->ScoreAt(c, i0 + i, j0 + j, nadir_m) : nadir_m) + ctx.score_offset[c];
      if (corrected) cd.correction.at<cv::Vec3f>(j, i) = ctx.seams->CorrectionAt(c, i0 + i, j0 + j);
    }
  }
  return cd;
}

// The photos that compose block q: those whose footprint's box meets it
// and that are the nearest photo, or blend with it, in one of its cells.
std::vector<int> PhotosComposing(const BlockContext& ctx, const PhotoSet& set, const BlockRect& q) {
  const double gsd = ctx.ortho.gsd_m;
  const double x0 = ctx.ortho.origin_x + q.x * gsd, y0 = ctx.ortho.origin_y - q.y * gsd;
  const double x1 = x0 + q.width * gsd, y1 = y0 - q.height * gsd;
  std::vector<int> near;
  for (int c : ctx.used) {
    const FootprintBox& f = ctx.foot[c];
    if (f.maxx < x0 || f.minx > x1 || f.maxy < y1 || f.miny > y0) continue;
    near.push_back(c);
  }
  const std::vector<Candidate> cands = Lattices(ctx, set, q, near);
  std::vector<bool> seen(cands.size(), false);
  for (const std::vector<int>& list : ActiveCandidates(cands, CellsAcross(q.width),
                                                       CellsAcross(q.height),
                                                       std::max(ctx.feather_m, 1e-6))) {
    for (int k : list) seen[k] = true;
  }
  std::vector<int> out;
  for (size_t k = 0; k < cands.size(); ++k) {
    if (seen[k]) out.push_back(cands[k].c);
  }
  return out;
}

}  // namespace

FootprintBox FootprintOf(const BundleResult& b, int c) {
  const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
  FootprintBox f;
  for (int k = 0; k <= 8; ++k) {
    const double t = k / 8.0;
    for (auto [u, v] : {std::pair{t * in.width, 0.0}, {t * in.width, 1.0 * in.height},
                        {0.0, t * in.height}, {1.0 * in.width, t * in.height}}) {
      const Eigen::Vector2d g = BackProject(b, c, u, v);
      if (!std::isfinite(g.x())) continue;
      f.minx = std::min(f.minx, g.x());
      f.maxx = std::max(f.maxx, g.x());
      f.miny = std::min(f.miny, g.y());
      f.maxy = std::max(f.maxy, g.y());
    }
  }
  return f;
}

void WidenForRelief(const BundleResult& b, int c, double deviation_m, FootprintBox* f) {
  const Eigen::Vector3d& o = b.cameras[c].center;
  const double height = std::max(1.0, o.z() - b.ground_z_m);
  const double reach = std::max(std::hypot(std::max(f->maxx - o.x(), o.x() - f->minx),
                                           std::max(f->maxy - o.y(), o.y() - f->miny)),
                                0.0);
  const double margin = deviation_m * reach / height + 1.0;
  f->minx -= margin;
  f->miny -= margin;
  f->maxx += margin;
  f->maxy += margin;
}

std::vector<std::vector<int>> ActiveCandidates(const std::vector<Candidate>& cands, int cells_x,
                                               int cells_y, double feather) {
  std::vector<std::vector<int>> active(static_cast<size_t>(cells_x) * cells_y);
  constexpr float kMargin = 0.01f;  // float rounding of the interpolation
  for (int j = 0; j < cells_y; ++j) {
    for (int i = 0; i < cells_x; ++i) {
      int reference = -1;
      float reference_max = 1e30f;
      std::vector<int>& list = active[static_cast<size_t>(j) * cells_x + i];
      for (size_t k = 0; k < cands.size(); ++k) {
        const Candidate& cd = cands[k];
        const float us[4] = {cd.u.at<float>(j, i), cd.u.at<float>(j, i + 1),
                             cd.u.at<float>(j + 1, i), cd.u.at<float>(j + 1, i + 1)};
        const float vs[4] = {cd.v.at<float>(j, i), cd.v.at<float>(j, i + 1),
                             cd.v.at<float>(j + 1, i), cd.v.at<float>(j + 1, i + 1)};
        const auto [umin, umax] = std::minmax({us[0], us[1], us[2], us[3]});
        const auto [vmin, vmax] = std::minmax({vs[0], vs[1], vs[2], vs[3]});
        const float cols = cd.cols, rows = cd.rows;
        if (umax < 1.0f - kMargin || vmax < 1.0f - kMargin || umin > cols - 1.0f + kMargin ||
            vmin > rows - 1.0f + kMargin) {
          continue;  // sees none of the cell
        }
        list.push_back(static_cast<int>(k));
        const bool whole = umin >= 1.0f + kMargin && vmin >= 1.0f + kMargin &&
                           umax <= cols - 1.0f - kMargin && vmax <= rows - 1.0f - kMargin;
        const float smax = std::max({cd.score.at<float>(j, i), cd.score.at<float>(j, i + 1),
                                     cd.score.at<float>(j + 1, i), cd.score.at<float>(j + 1, i + 1)});
        if (whole && smax < reference_max) {
          reference = static_cast<int>(k);
          reference_max = smax;
        }
      }
      if (reference < 0 || list.size() < 2) continue;
      const Candidate& r = cands[reference];
      const float limit = static_cast<float>(feather) + kMargin;
      std::vector<int> kept;
      for (int k : list) {
        const Candidate& cd = cands[k];
        const bool far = cd.score.at<float>(j, i) - r.score.at<float>(j, i) > limit &&
                         cd.score.at<float>(j, i + 1) - r.score.at<float>(j, i + 1) > limit &&
                         cd.score.at<float>(j + 1, i) - r.score.at<float>(j + 1, i) > limit &&
                         cd.score.at<float>(j + 1, i + 1) - r.score.at<float>(j + 1, i + 1) > limit;
        if (!far) kept.push_back(k);
      }
      list = std::move(kept);
    }
  }
  return active;
}

void AttachCorrections(const BlockContext& ctx, Candidate* cd) {
  const BundleResult& b = ctx.b;
  const Intrinsics& in = b.intrinsics[b.cameras[cd->c].intrinsics];
  cd->devignette = &ctx.devignette[b.cameras[cd->c].intrinsics];
  cd->cx = static_cast<float>(in.cx);
  cd->cy = static_cast<float>(in.cy);
  cd->inv_half_diagonal2 = static_cast<float>(1.0 / (in.cx * in.cx + in.cy * in.cy));
  const PhotoGain& g = ctx.ortho.gains[cd->c];
  cd->level = cv::Vec3f(g.level);
  cd->across = cv::Vec3f(g.across) * (1.0f / std::max(1, in.width));
  cd->down = cv::Vec3f(g.down) * (1.0f / std::max(1, in.height));
  if (!g.field.empty()) {
    cd->field = &g.field;
    cd->field_sx = static_cast<float>(g.field.cols - 1) / std::max(1, in.width);
    cd->field_sy = static_cast<float>(g.field.rows - 1) / std::max(1, in.height);
  }
}

std::vector<Candidate> Lattices(const BlockContext& ctx, const PhotoSet& set, const BlockRect& q,
                                const std::vector<int>& photos) {
  const int gw = q.width / kGridStep + 2, gh = q.height / kGridStep + 2;
  std::vector<Candidate> cands;
  for (int c : photos) cands.push_back(LatticeOf(ctx, set, c, q, gw, gh));
  return cands;
}

std::vector<std::vector<int>> ComposeSchedule(
    const BlockContext& ctx, const PhotoSet& set,
    const std::vector<std::vector<BlockRect>>& batches,
    std::vector<std::vector<std::vector<int>>>* photos_of) {
  photos_of->assign(batches.size(), {});
  std::vector<std::pair<size_t, size_t>> all_blocks;
  for (size_t k = 0; k < batches.size(); ++k) {
    (*photos_of)[k].resize(batches[k].size());
    for (size_t m = 0; m < batches[k].size(); ++m) all_blocks.emplace_back(k, m);
  }
  cv::parallel_for_(cv::Range(0, static_cast<int>(all_blocks.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const auto [k, m] = all_blocks[i];
      (*photos_of)[k][m] = PhotosComposing(ctx, set, batches[k][m]);
    }
  });
  std::vector<std::vector<int>> steps(set.photos.size());
  for (size_t k = 0; k < batches.size(); ++k) {
    for (const std::vector<int>& photos : (*photos_of)[k]) {
      for (int c : photos) {
        if (steps[c].empty() || steps[c].back() != static_cast<int>(k)) {
          steps[c].push_back(static_cast<int>(k));
        }
      }
    }
  }
  return steps;
}

}  // namespace fleetmap::imaging
