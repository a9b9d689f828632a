#include "imaging/mosaic/compose/compose_block.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "imaging/mosaic/compose/seam_shift.h"

namespace fleetmap::imaging {
namespace {

// One seam pixel in this many is sampled for the seam measure.
constexpr long long kSeamEvery = 23;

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

// The block's candidates with their photos decoded, and each one's
// vignetting and gain at hand.
std::vector<Candidate> CandidatesWithImages(const BlockContext& ctx, const PhotoSet& set,
                                            PhotoCache& cache, const BlockRect& q,
                                            const std::vector<int>& photos) {
  std::vector<Candidate> cands = Lattices(ctx, set, q, photos);
  for (Candidate& cd : cands) {
    cd.image = cache.Get(cd.c);
    cd.cols = static_cast<float>(cd.image->cols);
    cd.rows = static_cast<float>(cd.image->rows);
    AttachCorrections(ctx, &cd);
  }
  return cands;
}

// The block's pixels inside the area (255); empty when no area is given.
cv::Mat AreaMask(const BlockContext& ctx, const BlockRect& q) {
  if (ctx.area.empty()) return cv::Mat();
  const double gsd = ctx.ortho.gsd_m;
  const double x0 = ctx.ortho.origin_x + q.x * gsd, y0 = ctx.ortho.origin_y - q.y * gsd;
  cv::Mat mask = cv::Mat::zeros(q.height, q.width, CV_8U);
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
  return mask;
}

// The candidate whose nadir is nearest a pixel and the second nearest,
// with their distances; each one's pixel goes into `us`, `vs`.
struct Nearest {
  int best = -1, second = -1;
  float s1 = 1e30f, s2 = 1e30f;
};

Nearest NearestAt(const std::vector<Candidate>& cands, const std::vector<int>& list,
                  const CellWeights& w, std::vector<float>* us, std::vector<float>* vs) {
  Nearest n;
  for (int k : list) {
    const Candidate& cd = cands[k];
    const float u = Interpolate(cd.u, w), v = Interpolate(cd.v, w);
    if (u < 1.0f || v < 1.0f || u > cd.cols - 1.0f || v > cd.rows - 1.0f) continue;
    (*us)[k] = u;
    (*vs)[k] = v;
    if (list.size() == 1) {  // alone in its cell: no score to compare
      n.best = k;
      break;
    }
    const float s = Interpolate(cd.score, w);
    if (s < n.s1) {
      n.s2 = n.s1;
      n.second = n.best;
      n.s1 = s;
      n.best = k;
    } else if (s < n.s2) {
      n.s2 = s;
      n.second = k;
    }
  }
  return n;
}

// A candidate's colour at its pixel (u, v) of the full-size photo, block
// pixel w, with what the blender adds.
cv::Vec3f CorrectedColour(const Candidate& cd, float u, float v, const CellWeights& w) {
  cv::Vec3f c(0, 0, 0);
  CorrectedColour(cd, *cd.image, 1.0f, u, v, &c);
  return cd.correction.empty() ? c : c + Interpolate3(cd.correction, w);
}

// Where a seam is sampled: block pixel (x, y) and the two candidates.
struct SeamAt {
  int x, y, ka, kb;
};

// Per pixel of a block, what the seam measures need: the candidates that
// drew it (-1: none) and the next, and where the next was near enough to
// be compared, their brightness step (the photo of lower index less the
// other's) and difference.
struct PixelSeams {
  cv::Mat1i best, second;
  cv::Mat1f step, differ;  // DN, NaN where not compared
};

// The brightness step between two photos at a seam pixel is their
// difference averaged over the pixels this near (both sides, the same two
// photos compared): the step that shows as a photo's outline, without the
// texture's misregistration, which averages out.
constexpr int kStepReachPx = 4;

// One pixel: from its nearest candidate, feathered with the next within the
// feather, and the two compared within `compare_m` of the seam.
cv::Vec3f ComposePixel(const std::vector<Candidate>& cands, const Nearest& n, const CellWeights& w,
                       const std::vector<float>& us, const std::vector<float>& vs, double feather,
                       double compare_m, float* step, float* differ) {
  cv::Vec3f col = CorrectedColour(cands[n.best], us[n.best], vs[n.best], w);
  if (n.second < 0 || n.s2 - n.s1 >= std::max(feather, compare_m)) return col;
  const cv::Vec3f other = CorrectedColour(cands[n.second], us[n.second], vs[n.second], w);
  *step = 0;
  *differ = 0;
  for (int ch = 0; ch < 3; ++ch) {
    *step += (col[ch] - other[ch]) / 3;
    *differ += std::fabs(col[ch] - other[ch]) / 3;
  }
  if (n.s2 - n.s1 < feather) {
    const float w1 = static_cast<float>(0.5 + 0.5 * (n.s2 - n.s1) / feather);
    col = w1 * col + (1 - w1) * other;
  }
  return col;
}

// Every pixel of the block from its nearest candidate, feathered across
// the seams.
void ComposePixels(const BlockContext& ctx, const std::vector<Candidate>& cands,
                   const BlockRect& q, ComposedBlock* out, cv::Mat* labels, PixelSeams* ps) {
  const double feather = std::max(ctx.feather_m, 1e-6);
  // Beyond any score's change over one pixel, so that both sides of every
  // seam line are compared.
  const double compare_m = 4 * ctx.ortho.gsd_m;
  const int bw = q.width, bh = q.height;
  out->pixels.create(bh, bw, CV_8UC4);
  out->pixels.setTo(cv::Scalar(0, 0, 0, 0));
  labels->create(bh, bw, CV_32S);
  labels->setTo(cv::Scalar(-1));
  ps->best = cv::Mat1i(bh, bw, -1);
  ps->second = cv::Mat1i(bh, bw, -1);
  ps->step = cv::Mat1f(bh, bw, std::numeric_limits<float>::quiet_NaN());
  ps->differ = cv::Mat1f(bh, bw, 0.0f);
  const int cells_x = CellsAcross(bw), cells_y = CellsAcross(bh);
  const std::vector<std::vector<int>> active =
      ActiveCandidates(cands, cells_x, cells_y, std::max(feather, compare_m));
  std::vector<float> us(cands.size()), vs(cands.size());
  for (int y = 0; y < bh; ++y) {
    cv::Vec4b* row = out->pixels.ptr<cv::Vec4b>(y);
    for (int x = 0; x < bw; ++x) {
      const CellWeights w = WeightsAt(x, y);
      const Nearest n = NearestAt(cands, active[static_cast<size_t>(w.j) * cells_x + w.i], w, &us, &vs);
      if (n.best < 0) continue;
      labels->at<int>(y, x) = cands[n.best].c;
      ps->best(y, x) = n.best;
      ps->second(y, x) = n.second;
      const cv::Vec3f col = ComposePixel(cands, n, w, us, vs, feather, compare_m, &ps->step(y, x),
                                         &ps->differ(y, x));
      if (n.second >= 0 && cands[n.best].c > cands[n.second].c) ps->step(y, x) *= -1;
      row[x] = cv::Vec4b(cv::saturate_cast<uchar>(col[0]), cv::saturate_cast<uchar>(col[1]),
                         cv::saturate_cast<uchar>(col[2]), 255);
    }
  }
}

// The step between the two photos compared at seam pixel (x, y), averaged
// over kStepReachPx around it.
double StepAround(const PixelSeams& ps, int x, int y) {
  const int a = std::min(ps.best(y, x), ps.second(y, x)), b = std::max(ps.best(y, x), ps.second(y, x));
  double sum = 0;
  int count = 0;
  for (int j = std::max(0, y - kStepReachPx); j <= std::min(ps.step.rows - 1, y + kStepReachPx); ++j) {
    for (int i = std::max(0, x - kStepReachPx); i <= std::min(ps.step.cols - 1, x + kStepReachPx); ++i) {
      const int pa = ps.best(j, i), pb = ps.second(j, i);
      if (std::isnan(ps.step(j, i)) || std::min(pa, pb) != a || std::max(pa, pb) != b) continue;
      sum += ps.step(j, i);
      ++count;
    }
  }
  return sum / count;  // (x, y) itself counts
}

// The seam lines: the pixels whose photo is not their left or upper
// neighbour's. Their brightness steps between the two photos are summed,
// the disagreeing ones counted, and one in kSeamEvery, whose patch lies
// inside the block, kept for measuring.
void MeasureSeamLines(const cv::Mat& labels, const PixelSeams& ps, ComposedBlock* out,
                      std::vector<SeamAt>* seam_at) {
  constexpr int kHalf = kSeamPatch / 2;
  long long seam_hits = 0;
  for (int y = 0; y < labels.rows; ++y) {
    const int* label = labels.ptr<int>(y);
    const int* up = y > 0 ? labels.ptr<int>(y - 1) : nullptr;
    for (int x = 0; x < labels.cols; ++x) {
      const int l = label[x];
      const bool on_seam = l >= 0 && ((x > 0 && label[x - 1] >= 0 && label[x - 1] != l) ||
                                      (up && up[x] >= 0 && up[x] != l));
      if (!on_seam) continue;
      ++out->visibility.seam_pixels;
      if (std::isnan(ps.step(y, x))) continue;
      out->step_sum += std::fabs(StepAround(ps, x, y));
      ++out->step_count;
      if (ps.differ(y, x) > kDisagreeDn) ++out->visibility.disagreeing_pixels;
      if (x >= kHalf && y >= kHalf && x + kHalf <= labels.cols && y + kHalf <= labels.rows &&
          (++seam_hits % kSeamEvery) == 0) {
        seam_at->push_back({x, y, ps.best(y, x), ps.second(y, x)});
      }
    }
  }
}

// The misalignment at each seam sample, as a ground point with its photos.
void MeasureSeams(const BlockContext& ctx, const std::vector<Candidate>& cands,
                  const BlockRect& q, const std::vector<SeamAt>& seam_at,
                  std::vector<SeamSample>* seams) {
  if (seam_at.empty()) return;
  const double gsd = ctx.ortho.gsd_m;
  const double x0 = ctx.ortho.origin_x + q.x * gsd, y0 = ctx.ortho.origin_y - q.y * gsd;
  cv::Mat hann;
  cv::createHanningWindow(hann, cv::Size(kSeamPatch, kSeamPatch), CV_64F);
  for (const SeamAt& s : seam_at) {
    seams->push_back({Eigen::Vector2d(x0 + (s.x + 0.5) * gsd, y0 - (s.y + 0.5) * gsd),
                      cands[s.ka].c, cands[s.kb].c,
                      SeamShiftAt(cands, s.ka, s.kb, s.x, s.y, hann)});
  }
}

// The pixels inside the area (all the block's without one), and those of
// them with data.
void CountCoverage(const cv::Mat& area_mask, ComposedBlock* out) {
  cv::Mat alpha;
  cv::extractChannel(out->pixels, alpha, 3);
  if (!area_mask.empty()) {
    out->inside += cv::countNonZero(area_mask);
    cv::Mat both;
    cv::bitwise_and(alpha, area_mask, both);
    out->covered += cv::countNonZero(both);
  } else {
    out->inside += static_cast<long long>(out->pixels.cols) * out->pixels.rows;
    out->covered += cv::countNonZero(alpha);
  }
}

}  // namespace

std::vector<float> ScoreOffsets(const BundleResult& b, const std::vector<int>& used) {
  std::vector<float> offset(b.cameras.size(), 0.0f);
  for (int c : used) {
    if (c < static_cast<int>(b.component.size()) && b.component[c] != b.largest_group) {
      offset[c] = kOutsideBlockOffsetM;
    }
  }
  return offset;
}

ComposedBlock ComposeBlock(const BlockContext& ctx, const PhotoSet& set, PhotoCache& cache,
                           const BlockRect& q, const std::vector<int>& photos) {
  const std::vector<Candidate> cands = CandidatesWithImages(ctx, set, cache, q, photos);
  ComposedBlock out;
  std::vector<SeamAt> seam_at;
  cv::Mat labels;
  PixelSeams ps;
  ComposePixels(ctx, cands, q, &out, &labels, &ps);
  MeasureSeamLines(labels, ps, &out, &seam_at);
  MeasureSeamVisibility(out.pixels, labels, &out.visibility);
  MeasureSeams(ctx, cands, q, seam_at, &out.seams);
  CountCoverage(AreaMask(ctx, q), &out);
  return out;
}

}  // namespace fleetmap::imaging
