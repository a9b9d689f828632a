#pragma once
// Where the photos' pixels fall over an output block: exact projections on
// a lattice of kGridStep pixels, bilinear between, and the candidates (the
// photos that may see a block) with what composing needs of each.
#include <algorithm>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/bundle/ground_surface.h"
#include "imaging/mosaic/compose/block_order.h"
#include "imaging/mosaic/compose/ortho_result.h"
#include "mission/polygon.h"

namespace fleetmap::imaging {

struct SeamFields;

constexpr int kGridStep = 16;  // projections are exact every 16 px, bilinear between

/// The box a photo's footprint covers on the ground, UTM.
struct FootprintBox {
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
};

/// The box of photo c's footprint on the bundle's plane.
FootprintBox FootprintOf(const BundleResult& b, int c);

/// A footprint found on the plane, widened for a ground up to `deviation_m`
/// above or below it: an edge ray moves by the deviation times its
/// distance from the nadir over the height.
void WidenForRelief(const BundleResult& b, int c, double deviation_m, FootprintBox* f);

/// Node (i, j) of a map is pixel (i kGridStep, j kGridStep) of the block;
/// the pixels between are bilinear in the four nodes around them.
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

/// The colour lattice `nodes` (CV_32FC3) between its nodes.
inline cv::Vec3f Interpolate3(const cv::Mat& nodes, const CellWeights& w) {
  const cv::Vec3f* n0 = nodes.ptr<cv::Vec3f>(w.j);
  const cv::Vec3f* n1 = nodes.ptr<cv::Vec3f>(w.j + 1);
  return (n0[w.i] * (1 - w.ax) + n0[w.i + 1] * w.ax) * (1 - w.ay) +
         (n1[w.i] * (1 - w.ax) + n1[w.i + 1] * w.ax) * w.ay;
}

/// Bilinear sample at continuous pixel coordinates (corner convention).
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

/// What composing a block needs of the whole map.
struct BlockContext {
  const BundleResult& b;
  const OrthoResult& ortho;
  const std::vector<std::vector<float>>& devignette;  // InverseTable per camera
  const std::vector<int>& used;
  const std::vector<FootprintBox>& foot;
  const std::vector<mission::Polygon>& area;
  double feather_m;
  const GroundSurface* ground;  // nullptr: the bundle's plane
  const std::vector<float>& score_offset;  // per photo, added to its score
  const SeamFields* seams = nullptr;  // nullptr: the score is the distance from the nadir
};

/// A photo that may see a block: where each ground pixel falls in it (u, v)
/// and its distance from the nadir (score), at the grid nodes.
struct Candidate {
  int c;
  cv::Mat u, v, score;
  float cols = 0, rows = 0;  // the photo's size: the decoded image's, or its header's
  std::shared_ptr<const cv::Mat> image;
  const std::vector<float>* devignette = nullptr;  // 1 / V over p
  float cx = 0, cy = 0, inv_half_diagonal2 = 0;
  // Its PhotoGain, per pixel: gain = level + across (u - cx) + down (v - cy).
  cv::Vec3f level = cv::Vec3f(1, 1, 1), across = cv::Vec3f(0, 0, 0), down = cv::Vec3f(0, 0, 0);
  // Its gain field (PhotoGain::field), or nullptr, and the nodes a pixel.
  const cv::Mat1f* field = nullptr;
  float field_sx = 0, field_sy = 0;
  // What the blender adds to its colour, at the grid nodes (CV_32FC3); empty: nothing.
  cv::Mat correction;
};

/// A gain field's value at (x, y) in node units, bilinear, clamped to the
/// field's edge.
inline float FieldAt(const cv::Mat1f& f, float x, float y) {
  x = std::clamp(x, 0.0f, static_cast<float>(f.cols - 1));
  y = std::clamp(y, 0.0f, static_cast<float>(f.rows - 1));
  const int i = std::min(static_cast<int>(x), f.cols - 2), j = std::min(static_cast<int>(y), f.rows - 2);
  const float ax = x - i, ay = y - j;
  const float* r0 = f[j];
  const float* r1 = f[j + 1];
  return (r0[i] * (1 - ax) + r0[i + 1] * ax) * (1 - ay) + (r1[i] * (1 - ax) + r1[i + 1] * ax) * ay;
}

/// The gain of a candidate at its pixel (u, v), per channel.
inline cv::Vec3f GainAt(const Candidate& cd, float u, float v) {
  const cv::Vec3f g = cd.level + cd.across * (u - cd.cx) + cd.down * (v - cd.cy);
  return cd.field ? g * FieldAt(*cd.field, u * cd.field_sx, v * cd.field_sy) : g;
}

constexpr int kVignettingBins = 1024;
constexpr float kVignettingMaxP = 1.25f;  // InverseTable's range

/// 1 / V at pixel (u, v) of a candidate: what removes its vignetting.
inline float Devignette(const Candidate& cd, float u, float v) {
  const float p = ((u - cd.cx) * (u - cd.cx) + (v - cd.cy) * (v - cd.cy)) * cd.inv_half_diagonal2;
  const int k = std::min(kVignettingBins, static_cast<int>(p * (kVignettingBins / kVignettingMaxP)));
  return (*cd.devignette)[k];
}

/// A candidate's colour at its pixel (u, v) of `image`, a decode of the
/// photo reduced `scale` times, the vignetting removed and its gain applied;
/// false where the image does not reach.
inline bool CorrectedColour(const Candidate& cd, const cv::Mat& image, float scale, float u,
                            float v, cv::Vec3f* out) {
  cv::Vec3f c;
  if (!Bilinear(image, u / scale, v / scale, &c)) return false;
  c *= Devignette(cd, u, v);
  const cv::Vec3f g = GainAt(cd, u, v);
  *out = cv::Vec3f(c[0] * g[0], c[1] * g[1], c[2] * g[2]);
  return true;
}

/// Sets what removes a candidate's vignetting and applies its gain
/// (ctx.devignette, ctx.ortho.gains).
void AttachCorrections(const BlockContext& ctx, Candidate* cd);

/// For each grid cell of a block, the candidates that can be the nearest
/// photo or blend with it there. Differences of bilinear maps are bilinear,
/// so they are bounded by their values at the cell's corners: a candidate
/// that is farther than `feather` from one that sees the whole cell, at all
/// four corners, is neither anywhere in the cell.
std::vector<std::vector<int>> ActiveCandidates(const std::vector<Candidate>& cands, int cells_x,
                                               int cells_y, double feather);

/// The lattices of the given photos over block q, in their order.
std::vector<Candidate> Lattices(const BlockContext& ctx, const PhotoSet& set, const BlockRect& q,
                                const std::vector<int>& photos);

/// The lattice cells across `px` pixels.
inline int CellsAcross(int px) { return (px + kGridStep - 1) / kGridStep; }

/// The photos each block of `batches` is composed from (`photos_of`, by
/// batch and block), and the batches each photo is needed in (returned, by
/// photo), so that the cache decodes a photo again only when it cannot hold
/// it until then.
std::vector<std::vector<int>> ComposeSchedule(
    const BlockContext& ctx, const PhotoSet& set,
    const std::vector<std::vector<BlockRect>>& batches,
    std::vector<std::vector<std::vector<int>>>* photos_of);

}  // namespace fleetmap::imaging
