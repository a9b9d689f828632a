#include "imaging/mosaic/compose/compose_block.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "imaging/mosaic/compose/seam_shift.h"

namespace fleetmap::imaging {
namespace {

// One seam pixel in this many is sampled for the seam measure.
constexpr long long kSeamEvery = 97;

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
  const BundleResult& b = ctx.b;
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
    if (!g.field.empty()) {
      cd.field = &g.field;
      cd.field_sx = static_cast<float>(g.field.cols - 1) / std::max(1, in.width);
      cd.field_sy = static_cast<float>(g.field.rows - 1) / std::max(1, in.height);
    }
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

// A candidate's colour at its pixel (u, v), the vignetting removed and its
// gain applied.
cv::Vec3f CorrectedColour(const Candidate& cd, float u, float v) {
  cv::Vec3f c;
  Bilinear(*cd.image, u, v, &c);
  c *= Devignette(cd, u, v);
  const cv::Vec3f g = GainAt(cd, u, v);
  return cv::Vec3f(c[0] * g[0], c[1] * g[1], c[2] * g[2]);
}

// Where a seam is sampled: block pixel (x, y) and the two candidates.
struct SeamAt {
  int x, y, ka, kb;
};

// Every pixel of the block from its nearest candidate, feathered across
// the seams; the brightness steps on the seam lines counted, and one seam
// pixel in kSeamEvery kept for measuring.
void ComposePixels(const BlockContext& ctx, const std::vector<Candidate>& cands,
                   const BlockRect& q, ComposedBlock* out, cv::Mat* labels,
                   std::vector<SeamAt>* seam_at) {
  const double gsd = ctx.ortho.gsd_m;
  const double feather = std::max(ctx.feather_m, 1e-6);
  const int bw = q.width, bh = q.height;
  out->pixels.create(bh, bw, CV_8UC4);
  out->pixels.setTo(cv::Scalar(0, 0, 0, 0));
  labels->create(bh, bw, CV_32S);
  labels->setTo(cv::Scalar(-1));
  const int cells_x = CellsAcross(bw), cells_y = CellsAcross(bh);
  const std::vector<std::vector<int>> active = ActiveCandidates(cands, cells_x, cells_y, feather);
  constexpr int kHalf = kSeamPatch / 2;
  long long seam_hits = 0;
  std::vector<float> us(cands.size()), vs(cands.size());
  for (int y = 0; y < bh; ++y) {
    cv::Vec4b* row = out->pixels.ptr<cv::Vec4b>(y);
    int* label = labels->ptr<int>(y);
    for (int x = 0; x < bw; ++x) {
      const CellWeights w = WeightsAt(x, y);
      const Nearest n = NearestAt(cands, active[static_cast<size_t>(w.j) * cells_x + w.i], w, &us, &vs);
      if (n.best < 0) continue;
      label[x] = cands[n.best].c;
      cv::Vec3f col = CorrectedColour(cands[n.best], us[n.best], vs[n.best]);
      if (n.second >= 0 && n.s2 - n.s1 < feather) {
        const float w1 = static_cast<float>(0.5 + 0.5 * (n.s2 - n.s1) / feather);
        const cv::Vec3f other = CorrectedColour(cands[n.second], us[n.second], vs[n.second]);
        float step = 0, differ = 0;
        for (int ch = 0; ch < 3; ++ch) {
          step += col[ch] - other[ch];
          differ += std::fabs(col[ch] - other[ch]);
          col[ch] = w1 * col[ch] + (1 - w1) * other[ch];
        }
        // The brightness step between the two photos on the seam line:
        // what would show as a photo's outline.
        const bool on_seam = n.s2 - n.s1 < 2 * gsd;
        if (on_seam) {
          out->step_sum += std::fabs(step) / 3.0;
          ++out->step_count;
          ++out->visibility.seam_pixels;
          if (differ / 3 > kDisagreeDn) ++out->visibility.disagreeing_pixels;
        }
        // Seam samples whose patch lies inside the block.
        if (on_seam && x >= kHalf && y >= kHalf && x + kHalf <= bw && y + kHalf <= bh &&
            (++seam_hits % kSeamEvery) == 0) {
          seam_at->push_back({x, y, n.best, n.second});
        }
      }
      row[x] = cv::Vec4b(cv::saturate_cast<uchar>(col[0]), cv::saturate_cast<uchar>(col[1]),
                         cv::saturate_cast<uchar>(col[2]), 255);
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
  ComposePixels(ctx, cands, q, &out, &labels, &seam_at);
  MeasureSeamVisibility(out.pixels, labels, &out.visibility);
  MeasureSeams(ctx, cands, q, seam_at, &out.seams);
  CountCoverage(AreaMask(ctx, q), &out);
  return out;
}

}  // namespace fleetmap::imaging
