#include "imaging/mosaic/compose/exposure.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <utility>

#include "imaging/mosaic/compose/exposure_solve.h"
#include "imaging/mosaic/compose/lattice.h"

namespace fleetmap::imaging {

bool SampleColour(const GainInputs& in, int c, const Eigen::Vector2d& g, cv::Vec3f* colour,
                  double* u, double* v) {
  const cv::Mat& small = in.set.photos[c].preview;
  if (small.empty() || !ProjectGround(in.b, c, g.x(), g.y(), u, v)) return false;
  const double sx = static_cast<double>(small.cols) / in.set.photos[c].width_px;
  const double sy = static_cast<double>(small.rows) / in.set.photos[c].height_px;
  if (!Bilinear(small, *u * sx, *v * sy, colour)) return false;
  const int k = in.b.cameras[c].intrinsics;
  *colour *= static_cast<float>(1.0 / in.vignetting[k].Factor(RadiusSquaredAt(in.b.intrinsics[k], *u, *v)));
  return true;
}

std::vector<Overlap> Overlaps(const GainInputs& in, const std::vector<PhotoPair>& pairs) {
  const BundleResult& b = in.b;
  auto sample = [&](int c, const Eigen::Vector2d& g, cv::Vec3f* colour, double* x, double* y) {
    double u, v;
    if (!SampleColour(in, c, g, colour, &u, &v)) return false;
    const Intrinsics& k = b.intrinsics[b.cameras[c].intrinsics];
    *x = (u - k.cx) / std::max(1, k.width);
    *y = (v - k.cy) / std::max(1, k.height);
    return true;
  };
  std::vector<Overlap> out;
  for (const PhotoPair& pr : pairs) {
    if (!b.cameras[pr.a].registered || !b.cameras[pr.b].registered) continue;
    const Intrinsics& first = b.intrinsics[b.cameras[pr.a].intrinsics];
    Overlap o;
    o.a = pr.a;
    o.b = pr.b;
    int total = 0;
    for (int i = 1; i < 16; ++i) {
      for (int j = 1; j < 16; ++j) {
        const Eigen::Vector2d g = BackProject(b, pr.a, first.width * i / 16.0, first.height * j / 16.0);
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

std::vector<PhotoPair> OverlappingPairs(const BundleResult& b) {
  const int n = static_cast<int>(b.cameras.size());
  std::vector<FootprintBox> box(n);
  for (int c = 0; c < n; ++c) {
    if (b.cameras[c].registered) box[c] = FootprintOf(b, c);
  }
  std::vector<PhotoPair> out;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const FootprintBox& p = box[i];
      const FootprintBox& q = box[j];
      if (p.minx > p.maxx || q.minx > q.maxx) continue;  // not registered, or no footprint
      const double w = std::min(p.maxx, q.maxx) - std::max(p.minx, q.minx);
      const double h = std::min(p.maxy, q.maxy) - std::max(p.miny, q.miny);
      const double smaller = std::min((p.maxx - p.minx) * (p.maxy - p.miny),
                                      (q.maxx - q.minx) * (q.maxy - q.miny));
      if (w <= 0 || h <= 0 || w * h < 0.2 * smaller) continue;
      PhotoPair pr;
      pr.a = i, pr.b = j;
      out.push_back(pr);
    }
  }
  return out;
}

constexpr double kSigmaN = 10.0;  // DN, of a mean over an overlap

// Each overlap ties two photos, so A is sparse (a dense 2n x
// 2n matrix would take 3.2 GB at 10 000 photos, and its factorisation grows
// as n^3).
Eigen::VectorXd SolveNormalEquations(int n, std::vector<Eigen::Triplet<double>>* a, double prior,
                                     const Eigen::VectorXd& rhs, double fallback) {
  for (int i = 0; i < n; ++i) a->emplace_back(i, i, prior);
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(a->begin(), a->end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(m);
  if (ldlt.info() != Eigen::Success) return Eigen::VectorXd::Constant(n, fallback);
  return ldlt.solve(rhs);
}

double Luminance(const cv::Vec3d& bgr, const cv::Vec3d& level) {
  return 0.114 * bgr[0] * level[0] + 0.587 * bgr[1] * level[1] + 0.299 * bgr[2] * level[2];
}

void OverlapMeans(const Overlap& o, int ch, double* ma, double* mb, int* count) {
  *ma = *mb = 0;
  *count = 0;
  for (const OverlapPart& p : o.parts) {
    *ma += p.a[ch] * p.count, *mb += p.b[ch] * p.count, *count += p.count;
  }
  *ma /= std::max(1, *count), *mb /= std::max(1, *count);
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
      double ma, mb;
      int count;
      OverlapMeans(o, ch, &ma, &mb, &count);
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

namespace {

// Per photo, the brightness's tilt across it, the same in every channel so
// that no colour drifts (and no band ratio, so the vegetation index keeps
// its values): least squares of Y_a (1 + t_a . p_a) - Y_b (1 + t_b . p_b)
// over the overlaps' parts, Y the mean luminance at the photos' levels,
// pulled towards 0.
std::vector<Eigen::Vector2d> Tilts(const std::vector<Overlap>& overlaps,
                                   const std::vector<cv::Vec3d>& levels, int n) {
  constexpr double kSigmaTilt = 0.1;
  std::vector<Eigen::Triplet<double>> a;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
  for (const Overlap& o : overlaps) {
    for (const OverlapPart& p : o.parts) {
      if (p.count < 5) continue;
      const double ya = Luminance(p.a, levels[o.a]), yb = Luminance(p.b, levels[o.b]);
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



class TiltCompensator : public GainCompensator {
 public:
  std::vector<PhotoGain> Gains(const GainInputs& in) const override {
    const int n = static_cast<int>(in.set.photos.size());
    const std::vector<Overlap> overlaps = Overlaps(in, in.pairs);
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
};

}  // namespace

std::unique_ptr<GainCompensator> MakeGainCompensator(GainModel model) {
  switch (model) {
    case GainModel::kTilt:
      return std::make_unique<TiltCompensator>();
    case GainModel::kField:
      return MakeFieldCompensator();
  }
  return nullptr;
}

}  // namespace fleetmap::imaging
