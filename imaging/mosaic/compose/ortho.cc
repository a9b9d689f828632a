#include "imaging/mosaic/compose/ortho.h"

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <gdal_priv.h>
#include <limits>
#include <memory>
#include <ogr_spatialref.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "imaging/mosaic/compose/block_order.h"
#include "imaging/gdal_output.h"
#include "imaging/mosaic/outputs/overviews.h"
#include "imaging/mosaic/projection.h"
#include "imaging/mosaic/compose/seam_shift.h"
#include "core/error.h"
#include "core/stopwatch.h"

namespace fleetmap::imaging {
namespace {

constexpr int kGridStep = 16;  // projections are exact every 16 px, bilinear between



struct Footprint {
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
};

Footprint FootprintOf(const BundleResult& b, int c) {
  const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
  Footprint f;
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

// A footprint found on the plane, widened for a ground up to `deviation_m`
// above or below it: an edge ray moves by the deviation times its
// distance from the nadir over the height.
void WidenForRelief(const BundleResult& b, int c, double deviation_m, Footprint* f) {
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

// Node (i, j) of a map is pixel (i kGridStep, j kGridStep) of the block;
// the pixels between are bilinear in the four nodes around them.
struct CellWeights {
  int i, j;
  float ax, ay;
};

inline CellWeights WeightsAt(int x, int y) {
  constexpr float kInv = 1.0f / kGridStep;
  const int i = x / kGridStep, j = y / kGridStep;
  return {i, j, (x - i * kGridStep) * kInv, (y - j * kGridStep) * kInv};
}

inline float Interpolate(const cv::Mat& nodes, const CellWeights& w) {
  const float* n0 = nodes.ptr<float>(w.j);
  const float* n1 = nodes.ptr<float>(w.j + 1);
  return (n0[w.i] * (1 - w.ax) + n0[w.i + 1] * w.ax) * (1 - w.ay) +
         (n1[w.i] * (1 - w.ax) + n1[w.i + 1] * w.ax) * w.ay;
}

// Bilinear sample at continuous pixel coordinates (corner convention).
inline bool Bilinear(const cv::Mat& img, double u, double v, cv::Vec3f* out) {
  const double x = u - 0.5, y = v - 0.5;
  if (x < 0 || y < 0 || x > img.cols - 1.001 || y > img.rows - 1.001) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const cv::Vec3b* r0 = img.ptr<cv::Vec3b>(y0) + x0;
  const cv::Vec3b* r1 = img.ptr<cv::Vec3b>(y0 + 1) + x0;
  for (int c = 0; c < 3; ++c) {
    (*out)[c] = (r0[0][c] * (1 - ax) + r0[1][c] * ax) * (1 - ay) +
                (r1[0][c] * (1 - ax) + r1[1][c] * ax) * ay;
  }
  return true;
}

struct BlockContext {
  const BundleResult& b;
  const OrthoResult& ortho;
  const std::vector<std::vector<float>>& devignette;  // InverseTable per camera
  const std::vector<int>& used;
  const std::vector<Footprint>& foot;
  const std::vector<mission::Polygon>& area;
  double feather_m;
  const GroundSurface* ground;  // nullptr: the bundle's plane
  const std::vector<float>& score_offset;  // per photo, added to its distance from the nadir
};

// Photos outside the largest block are placed by their geotags alone and
// can be metres off (a fixed wing's photo taken in a bank sees ground far
// to the side of its geotag): they compose only the ground that no photo
// of the block sees.
constexpr float kOutsideBlockOffsetM = 1e4f;

std::vector<float> ScoreOffsets(const BundleResult& b, const std::vector<int>& used) {
  std::vector<float> offset(b.cameras.size(), 0.0f);
  for (int c : used) {
    if (c < static_cast<int>(b.component.size()) && b.component[c] != b.largest_group) {
      offset[c] = kOutsideBlockOffsetM;
    }
  }
  return offset;
}

// A photo that may see a block: where each ground pixel falls in it (u, v)
// and its distance from the nadir (score), at the grid nodes.
struct Candidate {
  int c;
  cv::Mat u, v, score;
  float cols = 0, rows = 0;  // the photo's size: the decoded image's, or its header's
  std::shared_ptr<const cv::Mat> image;
  const std::vector<float>* devignette = nullptr;  // 1 / V over p
  float cx = 0, cy = 0, inv_half_diagonal2 = 0;
  // Its PhotoGain, per pixel: gain = level + across (u - cx) + down (v - cy).
  cv::Vec3f level = cv::Vec3f(1, 1, 1), across = cv::Vec3f(0, 0, 0), down = cv::Vec3f(0, 0, 0);
};

// The gain of a candidate at its pixel (u, v), per channel.
inline cv::Vec3f GainAt(const Candidate& cd, float u, float v) {
  return cd.level + cd.across * (u - cd.cx) + cd.down * (v - cd.cy);
}

constexpr int kVignettingBins = 1024;
constexpr float kVignettingMaxP = 1.25f;  // InverseTable's range

// 1 / V at pixel (u, v) of a candidate: what removes its vignetting.
inline float Devignette(const Candidate& cd, float u, float v) {
  const float p = ((u - cd.cx) * (u - cd.cx) + (v - cd.cy) * (v - cd.cy)) * cd.inv_half_diagonal2;
  const int k = std::min(kVignettingBins, static_cast<int>(p * (kVignettingBins / kVignettingMaxP)));
  return (*cd.devignette)[k];
}

// For each grid cell of a block, the candidates that can be the nearest
// photo or blend with it there. Differences of bilinear maps are bilinear,
// so they are bounded by their values at the cell's corners: a candidate
// that is farther than `feather` from one that sees the whole cell, at all
// four corners, is neither anywhere in the cell.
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

// The seam misalignment at block pixel (x, y), where candidates ka and kb
// meet: their views of the kSeamPatch x kSeamPatch pixels around it,
// phase-correlated; -1 when they do not both see it or do not correlate.
double SeamShiftAt(const std::vector<Candidate>& cands, int ka, int kb, int x, int y,
                   const cv::Mat& hann) {
  cv::Mat pa(kSeamPatch, kSeamPatch, CV_64F), pb(kSeamPatch, kSeamPatch, CV_64F);
  for (int pass = 0; pass < 2; ++pass) {
    const Candidate& cd = cands[pass == 0 ? ka : kb];
    cv::Mat& patch = pass == 0 ? pa : pb;
    for (int j = 0; j < kSeamPatch; ++j) {
      for (int i = 0; i < kSeamPatch; ++i) {
        const CellWeights w = WeightsAt(x + i - kSeamPatch / 2, y + j - kSeamPatch / 2);
        cv::Vec3f col;
        if (!Bilinear(*cd.image, Interpolate(cd.u, w), Interpolate(cd.v, w), &col)) return -1.0;
        patch.at<double>(j, i) = 0.114 * col[0] + 0.587 * col[1] + 0.299 * col[2];
      }
    }
  }
  return SeamShiftPx(pa, pb, hann);
}

// Where photo c's pixels fall over a block whose top-left corner is
// (x0, y0) in UTM, on a gw x gh lattice of kGridStep pixels; the size is
// the photo header's until the image is decoded.
Candidate LatticeOf(const BlockContext& ctx, const PhotoSet& set, int c, double x0, double y0,
                    int gw, int gh) {
  const BundleResult& b = ctx.b;
  const double gsd = ctx.ortho.gsd_m;
  Candidate cd;
  cd.c = c;
  cd.cols = static_cast<float>(set.photos[c].width_px);
  cd.rows = static_cast<float>(set.photos[c].height_px);
  cd.u.create(gh, gw, CV_32F);
  cd.v.create(gh, gw, CV_32F);
  cd.score.create(gh, gw, CV_32F);
  for (int j = 0; j < gh; ++j) {
    for (int i = 0; i < gw; ++i) {
      const double x = x0 + (i * kGridStep + 0.5) * gsd, y = y0 - (j * kGridStep + 0.5) * gsd;
      double u = -1e6, v = -1e6;
      ProjectPoint(b, c, Eigen::Vector3d(x, y, ctx.ground ? ctx.ground->HeightAt(x, y) : b.ground_z_m),
                   &u, &v);
      cd.u.at<float>(j, i) = static_cast<float>(u);
      cd.v.at<float>(j, i) = static_cast<float>(v);
      cd.score.at<float>(j, i) =
          static_cast<float>(std::hypot(x - b.cameras[c].center.x(), y - b.cameras[c].center.y())) +
          ctx.score_offset[c];
    }
  }
  return cd;
}

// The lattices of the given photos over block q, in their order.
std::vector<Candidate> Lattices(const BlockContext& ctx, const PhotoSet& set, const BlockRect& q,
                                const std::vector<int>& photos) {
  const double gsd = ctx.ortho.gsd_m;
  const double x0 = ctx.ortho.origin_x + q.x * gsd, y0 = ctx.ortho.origin_y - q.y * gsd;
  const int gw = q.width / kGridStep + 2, gh = q.height / kGridStep + 2;
  std::vector<Candidate> cands;
  for (int c : photos) cands.push_back(LatticeOf(ctx, set, c, x0, y0, gw, gh));
  return cands;
}

int CellsAcross(int px) { return (px + kGridStep - 1) / kGridStep; }

// The photos that compose block q: those whose footprint's box meets it
// and that are the nearest photo, or blend with it, in one of its cells.
std::vector<int> PhotosComposing(const BlockContext& ctx, const PhotoSet& set, const BlockRect& q) {
  const double gsd = ctx.ortho.gsd_m;
  const double x0 = ctx.ortho.origin_x + q.x * gsd, y0 = ctx.ortho.origin_y - q.y * gsd;
  const double x1 = x0 + q.width * gsd, y1 = y0 - q.height * gsd;
  std::vector<int> near;
  for (int c : ctx.used) {
    const Footprint& f = ctx.foot[c];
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

// The photos each block of `batches` is composed from (`photos_of`, by
// batch and block), and the batches each photo is needed in (returned, by
// photo), so that the cache decodes a photo again only when it cannot hold
// it until then.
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

// One output block: the photos that compose it (PhotosComposing), nearest
// nadir wins, feathered across seams, exposure-compensated; coverage counts
// and seam samples.
void ComposeBlock(const BlockContext& ctx, const PhotoSet& set, PhotoCache& cache,
                  const BlockRect& q, const std::vector<int>& photos, cv::Mat* pixels,
                  long long* inside, long long* covered, std::vector<SeamSample>* seams,
                  double* step_sum, long long* step_count) {
  const BundleResult& b = ctx.b;
  const double gsd = ctx.ortho.gsd_m;
  const double feather = std::max(ctx.feather_m, 1e-6);
  const int bw = q.width, bh = q.height;
  const double x0 = ctx.ortho.origin_x + q.x * gsd, y0 = ctx.ortho.origin_y - q.y * gsd;
  std::vector<Candidate> cands = Lattices(ctx, set, q, photos);
  for (Candidate& cd : cands) {
    cd.image = cache.Get(cd.c);
    cd.cols = static_cast<float>(cd.image->cols);
    cd.rows = static_cast<float>(cd.image->rows);
    const Intrinsics& in = b.intrinsics[b.cameras[cd.c].intrinsics];
    cd.devignette = &ctx.devignette[b.cameras[cd.c].intrinsics];
    cd.cx = static_cast<float>(in.cx);
    cd.cy = static_cast<float>(in.cy);
    cd.inv_half_diagonal2 = static_cast<float>(1.0 / (in.cx * in.cx + in.cy * in.cy));
    const PhotoGain& g = ctx.ortho.gains[cd.c];
    cd.level = cv::Vec3f(g.level);
    cd.across = cv::Vec3f(g.across) * (1.0f / std::max(1, in.width));
    cd.down = cv::Vec3f(g.down) * (1.0f / std::max(1, in.height));
  }
  cv::Mat& block = *pixels;
  block.create(bh, bw, CV_8UC4);
  block.setTo(cv::Scalar(0, 0, 0, 0));
  cv::Mat mask;
  if (!ctx.area.empty()) {
    mask = cv::Mat::zeros(bh, bw, CV_8U);
    for (const mission::Polygon& p : ctx.area) {
      std::vector<std::vector<cv::Point>> rings;
      auto add = [&](const mission::Ring& ring) {
        std::vector<cv::Point> pts;
        for (const mission::Utm& pt : ring) {
          pts.emplace_back(static_cast<int>(std::lround((pt.x() - x0) / gsd * 16)),
                           static_cast<int>(std::lround((y0 - pt.y()) / gsd * 16)));
        }
        rings.push_back(pts);
      };
      add(p.outer);
      for (const mission::Ring& h : p.holes) add(h);
      cv::fillPoly(mask, rings, cv::Scalar(255), cv::LINE_8, 4);
    }
  }
  const int cells_x = CellsAcross(bw), cells_y = CellsAcross(bh);
  const std::vector<std::vector<int>> active = ActiveCandidates(cands, cells_x, cells_y, feather);
  struct SeamAt {
    int x, y, ka, kb;
  };
  std::vector<SeamAt> seam_at;
  constexpr int kHalf = kSeamPatch / 2;
  long long seam_hits = 0;
  std::vector<float> us(cands.size()), vs(cands.size());
  for (int y = 0; y < bh; ++y) {
    cv::Vec4b* out = block.ptr<cv::Vec4b>(y);
    for (int x = 0; x < bw; ++x) {
      const CellWeights w = WeightsAt(x, y);
      const std::vector<int>& list = active[static_cast<size_t>(w.j) * cells_x + w.i];
      int best = -1, second = -1;
      float s1 = 1e30f, s2 = 1e30f;
      for (int k : list) {
        const Candidate& cd = cands[k];
        const float u = Interpolate(cd.u, w), v = Interpolate(cd.v, w);
        if (u < 1.0f || v < 1.0f || u > cd.cols - 1.0f || v > cd.rows - 1.0f) {
          continue;
        }
        us[k] = u;
        vs[k] = v;
        if (list.size() == 1) {  // alone in its cell: no score to compare
          best = k;
          break;
        }
        const float s = Interpolate(cd.score, w);
        if (s < s1) {
          s2 = s1;
          second = best;
          s1 = s;
          best = k;
        } else if (s < s2) {
          s2 = s;
          second = k;
        }
      }
      if (best < 0) continue;
      cv::Vec3f c1;
      Bilinear(*cands[best].image, us[best], vs[best], &c1);
      c1 *= Devignette(cands[best], us[best], vs[best]);
      const cv::Vec3f g1 = GainAt(cands[best], us[best], vs[best]);
      cv::Vec3f col(c1[0] * g1[0], c1[1] * g1[1], c1[2] * g1[2]);
      if (second >= 0 && s2 - s1 < feather) {
        const float w1 = static_cast<float>(0.5 + 0.5 * (s2 - s1) / feather);
        cv::Vec3f c2;
        Bilinear(*cands[second].image, us[second], vs[second], &c2);
        c2 *= Devignette(cands[second], us[second], vs[second]);
        const cv::Vec3f g2 = GainAt(cands[second], us[second], vs[second]);
        float step = 0;
        for (int ch = 0; ch < 3; ++ch) {
          const float other = c2[ch] * g2[ch];
          step += col[ch] - other;
          col[ch] = w1 * col[ch] + (1 - w1) * other;
        }
        // The brightness step between the two photos on the seam line:
        // what would show as a photo's outline.
        if (s2 - s1 < 2 * gsd) {
          *step_sum += std::fabs(step) / 3.0;
          ++*step_count;
        }
        // Seam samples whose patch lies inside the block.
        if (s2 - s1 < 2 * gsd && x >= kHalf && y >= kHalf && x + kHalf <= bw &&
            y + kHalf <= bh && (++seam_hits % 97) == 0) {
          seam_at.push_back({x, y, best, second});
        }
      }
      out[x] = cv::Vec4b(cv::saturate_cast<uchar>(col[0]), cv::saturate_cast<uchar>(col[1]),
                         cv::saturate_cast<uchar>(col[2]), 255);
    }
  }
  if (!seam_at.empty()) {
    cv::Mat hann;
    cv::createHanningWindow(hann, cv::Size(kSeamPatch, kSeamPatch), CV_64F);
    for (const SeamAt& s : seam_at) {
      seams->push_back({Eigen::Vector2d(x0 + (s.x + 0.5) * gsd, y0 - (s.y + 0.5) * gsd),
                        cands[s.ka].c, cands[s.kb].c,
                        SeamShiftAt(cands, s.ka, s.kb, s.x, s.y, hann)});
    }
  }
  if (!ctx.area.empty()) {
    *inside += cv::countNonZero(mask);
    cv::Mat alpha;
    cv::extractChannel(block, alpha, 3);
    cv::Mat both;
    cv::bitwise_and(alpha, mask, both);
    *covered += cv::countNonZero(both);
  } else {
    *inside += static_cast<long long>(bw) * bh;
    cv::Mat alpha;
    cv::extractChannel(block, alpha, 3);
    *covered += cv::countNonZero(alpha);
  }
}

}  // namespace

PhotoCache::PhotoCache(const PhotoSet& set, double budget_mb, int gray_width_px)
    : set_(set),
      gray_width_px_(gray_width_px),
      budget_(static_cast<long long>(budget_mb * 1048576.0)),
      images_(set.photos.size()),
      last_use_(set.photos.size(), 0),
      undecodable_(set.photos.size(), false) {}

std::vector<int> PhotoCache::undecodable() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<int> out;
  for (size_t i = 0; i < undecodable_.size(); ++i) {
    if (undecodable_[i]) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::shared_ptr<const cv::Mat> PhotoCache::Get(int photo) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_use_[photo] = ++clock_;
    if (images_[photo]) return images_[photo];
  }
  // Decode outside the lock so that two threads decode two photos at once.
  const auto t0 = std::chrono::steady_clock::now();
  const Photo& p = set_.photos[photo];
  const int flags =
      gray_width_px_ > 0 ? ReducedGrayFlag(p.width_px, gray_width_px_) : cv::IMREAD_COLOR;
  auto image = std::make_shared<const cv::Mat>(DecodeImage(p.path, flags));
  const double took = SecondsSince(t0);
  std::lock_guard<std::mutex> lock(mutex_);
  if (images_[photo]) return images_[photo];  // another thread was faster
  decode_time_s_ += took;
  ++decodes_;
  if (image->empty()) undecodable_[photo] = true;
  images_[photo] = image;
  bytes_ += static_cast<long long>(image->total() * image->elemSize());
  while (bytes_ > budget_) {
    int victim = -1;
    for (size_t i = 0; i < images_.size(); ++i) {
      if (static_cast<int>(i) == photo || !images_[i]) continue;
      if (victim < 0 || NextUse(i) > NextUse(victim) ||
          (NextUse(i) == NextUse(victim) && last_use_[i] < last_use_[victim])) {
        victim = static_cast<int>(i);
      }
    }
    if (victim < 0) break;
    Drop(victim);
  }
  peak_bytes_ = std::max(peak_bytes_, bytes_);
  return image;
}

void PhotoCache::Drop(int photo) {
  bytes_ -= static_cast<long long>(images_[photo]->total() * images_[photo]->elemSize());
  images_[photo].reset();
}

// The step at which a photo is next needed (the later, the sooner it goes);
// 0 for all without a schedule (least recently used decides).
int PhotoCache::NextUse(size_t photo) const {
  if (steps_.empty()) return 0;
  const std::vector<int>& s = steps_[photo];
  const auto it = std::lower_bound(s.begin(), s.end(), step_);
  return it == s.end() ? std::numeric_limits<int>::max() : *it;
}

void PhotoCache::Schedule(std::vector<std::vector<int>> steps) {
  std::lock_guard<std::mutex> lock(mutex_);
  steps_ = std::move(steps);
  steps_.resize(images_.size());
  step_ = 0;
}

void PhotoCache::Advance(int step) {
  std::lock_guard<std::mutex> lock(mutex_);
  step_ = step;
  for (size_t i = 0; i < images_.size() && !steps_.empty(); ++i) {
    if (images_[i] && NextUse(i) == std::numeric_limits<int>::max()) Drop(static_cast<int>(i));
  }
}

void PhotoCache::ClearSchedule() {
  std::lock_guard<std::mutex> lock(mutex_);
  steps_.clear();
}

namespace {

// Where two photos see the same ground: their colours (after the
// vignetting) averaged over each of 3 x 3 parts of the first photo, with
// where in each photo that part lies, as (u - cx) / width, (v - cy) / height.
constexpr int kOverlapParts = 3;
struct OverlapPart {
  cv::Vec3d a, b;  // mean colours
  double ax = 0, ay = 0, bx = 0, by = 0;
  int count = 0;
};
struct Overlap {
  int a = 0, b = 0;
  std::array<OverlapPart, kOverlapParts * kOverlapParts> parts;
};

std::vector<Overlap> Overlaps(const PhotoSet& set, const BundleResult& b,
                              const std::vector<PhotoPair>& pairs,
                              const std::vector<Vignetting>& vignetting) {
  // The previews are enough for brightness over a photo.
  auto sample = [&](int c, const Eigen::Vector2d& g, cv::Vec3f* colour, double* x, double* y) {
    double u, v;
    const cv::Mat& small = set.photos[c].preview;
    if (small.empty() || !ProjectGround(b, c, g.x(), g.y(), &u, &v)) return false;
    const double sx = static_cast<double>(small.cols) / set.photos[c].width_px;
    const double sy = static_cast<double>(small.rows) / set.photos[c].height_px;
    if (!Bilinear(small, u * sx, v * sy, colour)) return false;
    const int k = b.cameras[c].intrinsics;
    const Intrinsics& in = b.intrinsics[k];
    *colour *= static_cast<float>(1.0 / vignetting[k].Factor(RadiusSquaredAt(in, u, v)));
    *x = (u - in.cx) / std::max(1, in.width);
    *y = (v - in.cy) / std::max(1, in.height);
    return true;
  };
  std::vector<Overlap> out;
  for (const PhotoPair& pr : pairs) {
    if (!b.cameras[pr.a].registered || !b.cameras[pr.b].registered) continue;
    const Intrinsics& in = b.intrinsics[b.cameras[pr.a].intrinsics];
    Overlap o;
    o.a = pr.a;
    o.b = pr.b;
    int total = 0;
    for (int i = 1; i < 16; ++i) {
      for (int j = 1; j < 16; ++j) {
        const Eigen::Vector2d g = BackProject(b, pr.a, in.width * i / 16.0, in.height * j / 16.0);
        cv::Vec3f ca, cb;
        double ax, ay, bx, by;
        if (!std::isfinite(g.x()) || !sample(pr.a, g, &ca, &ax, &ay) ||
            !sample(pr.b, g, &cb, &bx, &by)) {
          continue;
        }
        OverlapPart& p = o.parts[((j - 1) * kOverlapParts / 15) * kOverlapParts +
                                 (i - 1) * kOverlapParts / 15];
        p.a += cv::Vec3d(ca), p.b += cv::Vec3d(cb);
        p.ax += ax, p.ay += ay, p.bx += bx, p.by += by;
        ++p.count;
        ++total;
      }
    }
    if (total < 10) continue;
    for (OverlapPart& p : o.parts) {
      if (p.count == 0) continue;
      const double k = 1.0 / p.count;
      p.a *= k, p.b *= k;
      p.ax *= k, p.ay *= k, p.bx *= k, p.by *= k;
    }
    out.push_back(o);
  }
  return out;
}

constexpr double kSigmaN = 10.0;  // DN, of a mean over an overlap

// The solution of (A + prior I) x = rhs, A given as triplets (summed where
// they repeat): each overlap ties two photos, so A is sparse (a dense 2n x
// 2n matrix would take 3.2 GB at 10 000 photos, and its factorisation grows
// as n^3). `fallback` (what the prior pulls towards) if it cannot be solved.
Eigen::VectorXd SolveNormalEquations(int n, std::vector<Eigen::Triplet<double>>* a, double prior,
                                     const Eigen::VectorXd& rhs, double fallback) {
  for (int i = 0; i < n; ++i) a->emplace_back(i, i, prior);
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(a->begin(), a->end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(m);
  if (ldlt.info() != Eigen::Success) return Eigen::VectorXd::Constant(n, fallback);
  return ldlt.solve(rhs);
}

// Per photo and channel, the level: least squares of sum N (g_a m_a -
// g_b m_b)^2 / sn^2 over the overlaps' means + sum (1 - g)^2 / sg^2
// (OpenCV's GainCompensator model).
std::vector<cv::Vec3d> Levels(const std::vector<Overlap>& overlaps, int n) {
  constexpr double kSigmaG = 0.1;
  std::vector<cv::Vec3d> levels(n, cv::Vec3d(1, 1, 1));
  for (int ch = 0; ch < 3; ++ch) {
    std::vector<Eigen::Triplet<double>> a;
    for (const Overlap& o : overlaps) {
      double ma = 0, mb = 0;
      int count = 0;
      for (const OverlapPart& p : o.parts) {
        ma += p.a[ch] * p.count, mb += p.b[ch] * p.count, count += p.count;
      }
      ma /= count, mb /= count;
      const double w = count / (kSigmaN * kSigmaN);
      a.emplace_back(o.a, o.a, w * ma * ma);
      a.emplace_back(o.b, o.b, w * mb * mb);
      a.emplace_back(o.a, o.b, -w * ma * mb);
      a.emplace_back(o.b, o.a, -w * ma * mb);
    }
    const Eigen::VectorXd rhs = Eigen::VectorXd::Constant(n, 1.0 / (kSigmaG * kSigmaG));
    const Eigen::VectorXd x = SolveNormalEquations(n, &a, 1.0 / (kSigmaG * kSigmaG), rhs, 1.0);
    for (int i = 0; i < n; ++i) levels[i][ch] = std::clamp(x(i), 0.5, 2.0);
  }
  return levels;
}

// Per photo, the brightness's tilt across it, the same in every channel so
// that no colour drifts (and no band ratio, so the vegetation index keeps
// its values): least squares of Y_a (1 + t_a . p_a) - Y_b (1 + t_b . p_b)
// over the overlaps' parts, Y the mean luminance at the photos' levels,
// pulled towards 0.
std::vector<Eigen::Vector2d> Tilts(const std::vector<Overlap>& overlaps,
                                   const std::vector<cv::Vec3d>& levels, int n) {
  constexpr double kSigmaTilt = 0.1;
  auto luminance = [](const cv::Vec3d& bgr, const cv::Vec3d& level) {
    return 0.114 * bgr[0] * level[0] + 0.587 * bgr[1] * level[1] + 0.299 * bgr[2] * level[2];
  };
  std::vector<Eigen::Triplet<double>> a;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
  for (const Overlap& o : overlaps) {
    for (const OverlapPart& p : o.parts) {
      if (p.count < 5) continue;
      const double ya = luminance(p.a, levels[o.a]), yb = luminance(p.b, levels[o.b]);
      const double row[4] = {ya * p.ax, ya * p.ay, -yb * p.bx, -yb * p.by};
      const int at[4] = {2 * o.a, 2 * o.a + 1, 2 * o.b, 2 * o.b + 1};
      const double w = p.count / (kSigmaN * kSigmaN);
      for (int r = 0; r < 4; ++r) {
        rhs(at[r]) -= w * row[r] * (ya - yb);
        for (int c = 0; c < 4; ++c) a.emplace_back(at[r], at[c], w * row[r] * row[c]);
      }
    }
  }
  const Eigen::VectorXd t = SolveNormalEquations(2 * n, &a, 1.0 / (kSigmaTilt * kSigmaTilt), rhs, 0.0);
  std::vector<Eigen::Vector2d> tilts(n);
  for (int i = 0; i < n; ++i) {
    tilts[i] = Eigen::Vector2d(std::clamp(t(2 * i), -0.5, 0.5), std::clamp(t(2 * i + 1), -0.5, 0.5));
  }
  return tilts;
}

}  // namespace

std::vector<PhotoGain> ExposureGains(const PhotoSet& set, const BundleResult& b,
                                     const std::vector<PhotoPair>& pairs,
                                     const std::vector<Vignetting>& vignetting) {
  const int n = static_cast<int>(set.photos.size());
  const std::vector<Overlap> overlaps = Overlaps(set, b, pairs, vignetting);
  const std::vector<cv::Vec3d> levels = Levels(overlaps, n);
  const std::vector<Eigen::Vector2d> tilts = Tilts(overlaps, levels, n);
  std::vector<PhotoGain> gains(n);
  for (int i = 0; i < n; ++i) {
    gains[i].level = levels[i];
    gains[i].across = levels[i] * tilts[i].x();
    gains[i].down = levels[i] * tilts[i].y();
  }
  return gains;
}

OrthoResult WriteOrthomosaic(const PhotoSet& set, const BundleResult& b,
                             const GroundSurface* ground, const std::vector<PhotoPair>& pairs, const MosaicOptions& o,
                             PhotoCache& cache, const std::optional<mission::Box>& clip,
                             const std::vector<mission::Polygon>& area, int epsg,
                             const std::filesystem::path& path, const ProgressFn& progress) {
  OrthoResult r;
  const int n = static_cast<int>(set.photos.size());
  std::vector<int> used;
  std::vector<double> gsds;
  std::vector<Footprint> foot(n);
  Footprint all;
  double deviation_m = 0;  // the ground's farthest from the plane
  if (ground) {
    for (double z : ground->z) deviation_m = std::max(deviation_m, std::fabs(z - b.ground_z_m));
  }
  for (int c = 0; c < n; ++c) {
    if (!b.cameras[c].registered) continue;
    foot[c] = FootprintOf(b, c);
    if (foot[c].minx > foot[c].maxx) continue;
    if (ground) WidenForRelief(b, c, deviation_m, &foot[c]);
    used.push_back(c);
    const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
    gsds.push_back((b.cameras[c].center.z() - b.ground_z_m) / in.f);
    all.minx = std::min(all.minx, foot[c].minx);
    all.miny = std::min(all.miny, foot[c].miny);
    all.maxx = std::max(all.maxx, foot[c].maxx);
    all.maxy = std::max(all.maxy, foot[c].maxy);
  }
  if (used.size() < 2) {
    throw Error("mosaic", "fewer than 2 photos were registered; nothing to mosaic", 4);
  }
  r.photos_used = static_cast<int>(used.size());
  std::sort(gsds.begin(), gsds.end());
  r.gsd_m = o.gsd_m > 0 ? o.gsd_m : gsds[gsds.size() / 2];
  if (clip) {
    all.minx = std::max(all.minx, clip->min.x());
    all.miny = std::max(all.miny, clip->min.y());
    all.maxx = std::min(all.maxx, clip->max.x());
    all.maxy = std::min(all.maxy, clip->max.y());
  }
  const double gsd = r.gsd_m;
  r.origin_x = std::floor(all.minx / gsd) * gsd;
  r.origin_y = std::ceil(all.maxy / gsd) * gsd;
  r.width_px = static_cast<int>(std::ceil((all.maxx - r.origin_x) / gsd));
  r.height_px = static_cast<int>(std::ceil((r.origin_y - all.miny) / gsd));
  r.vignetting = o.vignetting_correction ? EstimateVignetting(set, b, pairs)
                                         : std::vector<Vignetting>(b.intrinsics.size());
  std::vector<std::vector<float>> devignette;
  for (const Vignetting& v : r.vignetting) devignette.push_back(InverseTable(v, kVignettingBins));
  r.gains = o.exposure_compensation ? ExposureGains(set, b, pairs, r.vignetting)
                                    : std::vector<PhotoGain>(n);

  GDALAllRegister();
  const ScopedGdalCacheLimit cache_limit(256ll << 20);
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path tmp = path.parent_path() / ("." + path.filename().string() + ".blocks.tif");
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  CPLStringList topt;
  topt.SetNameValue("TILED", "YES");
  topt.SetNameValue("BLOCKXSIZE", std::to_string(o.block_px).c_str());
  topt.SetNameValue("BLOCKYSIZE", std::to_string(o.block_px).c_str());
  topt.SetNameValue("BIGTIFF", "IF_SAFER");
  topt.SetNameValue("PHOTOMETRIC", "RGB");
  topt.SetNameValue("ALPHA", "YES");
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(
      gtiff->Create(tmp.c_str(), r.width_px, r.height_px, 4, GDT_Byte, topt.List()));
  if (!ds) FailRaster(tmp, "cannot create the mosaic");
  double gt[6] = {r.origin_x, gsd, 0, r.origin_y, 0, -gsd};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  ds->SetSpatialRef(&srs);
  // The overviews are made block by block with the map, so that the COG
  // driver copies them instead of reading the whole map again for them.
  const std::vector<int> factors = OverviewFactors(r.width_px, r.height_px, o.block_px);
  if (!factors.empty() &&
      ds->BuildOverviews("NONE", static_cast<int>(factors.size()), factors.data(), 0, nullptr,
                         nullptr, nullptr) != CE_None) {
    FailRaster(tmp, "cannot make the overviews");
  }

  const int bs = o.block_px;
  struct Block {
    int x = 0, y = 0;
    cv::Mat pixels;  // BGRA
    std::vector<cv::Mat> pyramid;
    long long inside = 0, covered = 0;
    std::vector<SeamSample> seams;
    double step_sum = 0;
    long long step_count = 0;
  };
  const std::vector<float> score_offset = ScoreOffsets(b, used);
  const BlockContext ctx{b, r, devignette, used, foot, area, o.feather_m, ground, score_offset};
  // Blocks in an order that keeps a photo's blocks together: tiles of a
  // third of a photo's footprint (so that the photos of a tile fit the
  // cache), batches of at least 8 blocks for the threads.
  std::vector<double> sides;
  for (int c : used) {
    sides.push_back(std::min(foot[c].maxx - foot[c].minx, foot[c].maxy - foot[c].miny) / gsd);
  }
  std::nth_element(sides.begin(), sides.begin() + sides.size() / 2, sides.end());
  const int tile = std::max(1, static_cast<int>(sides[sides.size() / 2] / bs / 3));
  const std::vector<std::vector<BlockRect>> batches =
      ComposeOrder(r.width_px, r.height_px, bs, tile, std::max(8, tile * tile));
  std::vector<std::vector<std::vector<int>>> photos_of;
  std::vector<std::vector<int>> steps = ComposeSchedule(ctx, set, batches, &photos_of);
  for (int c : used) {
    if (steps[c].empty()) r.photos_hidden.push_back(c);
  }
  r.photos_used = static_cast<int>(used.size() - r.photos_hidden.size());
  cache.Schedule(std::move(steps));
  long long inside = 0, covered = 0, blocks_done = 0, blocks_total = 0, step_count = 0;
  double step_sum = 0;
  for (const auto& batch : batches) blocks_total += static_cast<long long>(batch.size());
  for (size_t k = 0; k < batches.size(); ++k) {
    cache.Advance(static_cast<int>(k));
    // A batch of blocks in parallel, written in order: deterministic.
    std::vector<Block> row;
    for (const BlockRect& q : batches[k]) row.push_back({q.x, q.y, {}, {}, 0, 0, {}, 0, 0});
    cv::parallel_for_(cv::Range(0, static_cast<int>(row.size())), [&](const cv::Range& range) {
      for (int m = range.start; m < range.end; ++m) {
        Block& blk = row[m];
        const BlockRect& q = batches[k][m];
        ComposeBlock(ctx, set, cache, q, photos_of[k][m], &blk.pixels, &blk.inside, &blk.covered,
                     &blk.seams, &blk.step_sum, &blk.step_count);
        blk.pyramid = BlockPyramid(blk.pixels, factors.size());
      }
    });
    for (Block& blk : row) {
      inside += blk.inside;
      covered += blk.covered;
      step_sum += blk.step_sum;
      step_count += blk.step_count;
      r.seams.insert(r.seams.end(), blk.seams.begin(), blk.seams.end());
      int bands[4] = {3, 2, 1, 4};  // BGRA -> RGBA
      if (ds->RasterIO(GF_Write, blk.x, blk.y, blk.pixels.cols, blk.pixels.rows, blk.pixels.data,
                       blk.pixels.cols, blk.pixels.rows, GDT_Byte, 4, bands, 4,
                       static_cast<GSpacing>(blk.pixels.step[0]), 1, nullptr) != CE_None) {
        FailRaster(tmp, "cannot write a block");
      }
      if (!WriteBlockPyramid(ds.get(), factors, blk.pyramid, blk.x, blk.y)) {
        FailRaster(tmp, "cannot write a block's overviews");
      }
    }
    blocks_done += static_cast<long long>(row.size());
    if (progress) progress(blocks_done, blocks_total);
  }
  cache.ClearSchedule();
  r.coverage_pct = inside > 0 ? 100.0 * covered / inside : 0.0;
  r.seam_step_dn = step_count > 0 ? step_sum / step_count : 0.0;
  ds->FlushCache();
  r.compose_time_s = SecondsSince(t0);

  // The Cloud Optimized GeoTIFF, with overviews.
  const auto t1 = std::chrono::steady_clock::now();
  CPLStringList copt = CogOptions(o.compress, o.block_px, false);
  copt.SetNameValue("OVERVIEWS", "FORCE_USE_EXISTING");
  CopyToCog(std::move(ds), tmp, path, copt, "cannot write the Cloud Optimized GeoTIFF");
  r.cog_time_s = SecondsSince(t1);
  return r;
}

}  // namespace fleetmap::imaging
