// The gain field of exposure.h: a smooth luminance gain over each photo,
// solved in logs over every two photos whose footprints overlap.
#include <Eigen/Core>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "imaging/mosaic/compose/exposure_solve.h"
#include "imaging/mosaic/compose/lattice.h"

namespace fleetmap::imaging {
namespace {

// The gain fields' lattice: nodes across and down each photo, and the
// samples taken over each pair's overlap (a lattice over its first photo).
constexpr int kFieldNodes = 8;
constexpr int kFieldSamples = 16;
// Samples whose two views differ by more than this share of their mean
// are left out: parallax (trees, roofs) or a misregistration, not light.
constexpr double kFieldOutlier = 0.25;
// A node's gain stays within a factor of 2 (log 2 = 0.69).
constexpr double kMaxLogGain = 0.7;

struct FieldSample {
  int a = 0, b = 0;
  double ya = 0, yb = 0;                // luminance at the photos' levels
  double ua = 0, va = 0, ub = 0, vb = 0;  // where, in node units
};

// The samples of one pair's overlap, on a lattice over its first photo.
std::vector<FieldSample> PairSamples(const GainInputs& in, const PhotoPair& pr,
                                     const std::vector<cv::Vec3d>& levels) {
  const BundleResult& b = in.b;
  std::vector<FieldSample> out;
  if (!b.cameras[pr.a].registered || !b.cameras[pr.b].registered) return out;
  auto nodes = [&](int c, double u, double v, double* nu, double* nv) {
    const Intrinsics& k = b.intrinsics[b.cameras[c].intrinsics];
    *nu = u * (kFieldNodes - 1) / std::max(1, k.width);
    *nv = v * (kFieldNodes - 1) / std::max(1, k.height);
  };
  const Intrinsics& first = b.intrinsics[b.cameras[pr.a].intrinsics];
  for (int j = 0; j < kFieldSamples; ++j) {
    for (int i = 0; i < kFieldSamples; ++i) {
      const Eigen::Vector2d g = BackProject(b, pr.a, first.width * (i + 0.5) / kFieldSamples,
                                            first.height * (j + 0.5) / kFieldSamples);
      cv::Vec3f ca, cb;
      double ua, va, ub, vb;
      if (!std::isfinite(g.x()) || !SampleColour(in, pr.a, g, &ca, &ua, &va) ||
          !SampleColour(in, pr.b, g, &cb, &ub, &vb)) {
        continue;
      }
      FieldSample s;
      s.a = pr.a, s.b = pr.b;
      s.ya = Luminance(cv::Vec3d(ca), levels[pr.a]), s.yb = Luminance(cv::Vec3d(cb), levels[pr.b]);
      if (s.ya < 1 || s.yb < 1 || std::fabs(s.ya - s.yb) > kFieldOutlier * 0.5 * (s.ya + s.yb)) {
        continue;
      }
      nodes(pr.a, ua, va, &s.ua, &s.va);
      nodes(pr.b, ub, vb, &s.ub, &s.vb);
      out.push_back(s);
    }
  }
  return out;
}

// The four nodes round (u, v) of a field, numbered from `slot` x kNodes,
// and their bilinear weights.
void FieldWeights(int slot, double u, double v, int at[4], double w[4]) {
  const int i = std::clamp(static_cast<int>(u), 0, kFieldNodes - 2);
  const int j = std::clamp(static_cast<int>(v), 0, kFieldNodes - 2);
  const double ax = std::clamp(u - i, 0.0, 1.0), ay = std::clamp(v - j, 0.0, 1.0);
  const int base = slot * kFieldNodes * kFieldNodes;
  at[0] = base + j * kFieldNodes + i, w[0] = (1 - ax) * (1 - ay);
  at[1] = at[0] + 1, w[1] = ax * (1 - ay);
  at[2] = at[0] + kFieldNodes, w[2] = (1 - ax) * ay;
  at[3] = at[2] + 1, w[3] = ax * ay;
}

// Of the log of a sample's two views' ratio; of a node's log gain; of the
// difference of two neighbouring nodes' log gains.
constexpr double kSigmaSample = 0.03;
constexpr double kSigmaField = 0.2;
constexpr double kSigmaSmooth = 0.05;
constexpr int kNodes = kFieldNodes * kFieldNodes;

// One pair's samples' terms of the normal equations, summed over a dense
// block of its two photos' nodes first (a's, then b's) and added as that
// block's non-zero entries: a triplet per sample and entry took 1.1 GB on
// Belmonte's 3 784 pairs (24 x 24 samples a pair).
void AddPairTerms(const std::vector<FieldSample>& samples, std::vector<Eigen::Triplet<double>>* a,
                  Eigen::VectorXd* rhs) {
  if (samples.empty()) return;
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(2 * kNodes, 2 * kNodes);
  Eigen::VectorXd local = Eigen::VectorXd::Zero(2 * kNodes);
  const double ws = 1.0 / (kSigmaSample * kSigmaSample);
  for (const FieldSample& s : samples) {
    int at[8];
    double row[8];
    FieldWeights(0, s.ua, s.va, at, row);
    FieldWeights(1, s.ub, s.vb, at + 4, row + 4);
    for (int k = 4; k < 8; ++k) row[k] = -row[k];
    const double d = std::log(s.yb / s.ya);
    for (int r = 0; r < 8; ++r) {
      local(at[r]) += ws * row[r] * d;
      for (int c = 0; c < 8; ++c) block(at[r], at[c]) += ws * row[r] * row[c];
    }
  }
  const int base[2] = {samples[0].a * kNodes, samples[0].b * kNodes};
  for (int r = 0; r < 2 * kNodes; ++r) {
    const int gr = base[r / kNodes] + r % kNodes;
    (*rhs)(gr) += local(r);
    for (int c = 0; c < 2 * kNodes; ++c) {
      if (block(r, c) != 0.0) a->emplace_back(gr, base[c / kNodes] + c % kNodes, block(r, c));
    }
  }
}

// Each node pulled towards its right and lower neighbours.
void AddSmoothness(int n, std::vector<Eigen::Triplet<double>>* a) {
  const double wn = 1.0 / (kSigmaSmooth * kSigmaSmooth);
  for (int k = 0; k < n * kNodes; ++k) {
    const int i = k % kFieldNodes, j = (k % kNodes) / kFieldNodes;
    for (const int m : {i + 1 < kFieldNodes ? k + 1 : -1, j + 1 < kFieldNodes ? k + kFieldNodes : -1}) {
      if (m < 0) continue;
      a->emplace_back(k, k, wn), a->emplace_back(m, m, wn);
      a->emplace_back(k, m, -wn), a->emplace_back(m, k, -wn);
    }
  }
}

// The solution of (A + prior I) x = rhs by conjugate gradients, which need
// only the matrix (64 unknowns a photo; Seneca's converged in 279
// iterations); 0 where it does not converge.
Eigen::VectorXd SolveIteratively(int n, std::vector<Eigen::Triplet<double>>* a, double prior,
                                 const Eigen::VectorXd& rhs) {
  for (int i = 0; i < n; ++i) a->emplace_back(i, i, prior);
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(a->begin(), a->end());
  a->clear();
  a->shrink_to_fit();
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-8);
  cg.setMaxIterations(2000);
  cg.compute(m);
  const Eigen::VectorXd x = cg.solve(rhs);
  return cg.info() == Eigen::Success ? x : Eigen::VectorXd::Zero(n);
}

// Per photo, a luminance gain on kFieldNodes x kFieldNodes nodes: least
// squares of log(Y_b / Y_a) = f_a(p_a) - f_b(p_b) over the samples, f the
// log gain, each node pulled towards 0 and towards its neighbours (OpenCV's
// BlocksGainCompensator solves gains per block and smooths them; here the
// smoothing is a term of the one solve, so that a node no overlap sees
// follows its neighbours). In logs, so that no solution gains by darkening
// every photo (ratios do not shrink as gains do).
std::vector<cv::Mat1f> Fields(const GainInputs& in, const std::vector<PhotoPair>& pairs,
                              const std::vector<cv::Vec3d>& levels) {
  const int n = static_cast<int>(in.set.photos.size());
  std::vector<Eigen::Triplet<double>> a;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n * kNodes);
  for (const PhotoPair& pr : pairs) AddPairTerms(PairSamples(in, pr, levels), &a, &rhs);
  AddSmoothness(n, &a);
  const double prior = 1.0 / (kSigmaField * kSigmaField);
  const Eigen::VectorXd x = SolveIteratively(n * kNodes, &a, prior, rhs);
  std::vector<cv::Mat1f> fields(n);
  for (int c = 0; c < n; ++c) {
    fields[c].create(kFieldNodes, kFieldNodes);
    for (int k = 0; k < kNodes; ++k) {
      fields[c](k / kFieldNodes, k % kFieldNodes) =
          static_cast<float>(std::exp(std::clamp(x(c * kNodes + k), -kMaxLogGain, kMaxLogGain)));
    }
  }
  return fields;
}

// Per photo and channel, the level, in logs as the fields are: least
// squares of log g_a - log g_b = log(m_b / m_a) over the overlaps' means,
// each pulled towards 0. Solved as gains (Levels) over every overlapping
// pair, the levels shrank to 0.55 on Seneca and the map darkened by a third.
std::vector<cv::Vec3d> LogLevels(const std::vector<Overlap>& overlaps, int n) {
  constexpr double kSigmaLogLevel = 0.1;
  constexpr double kSigmaMeanDn = 10.0;  // of an overlap's mean
  std::vector<cv::Vec3d> levels(n, cv::Vec3d(1, 1, 1));
  for (int ch = 0; ch < 3; ++ch) {
    std::vector<Eigen::Triplet<double>> a;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (const Overlap& o : overlaps) {
      double ma, mb;
      int count;
      OverlapMeans(o, ch, &ma, &mb, &count);
      if (ma < 1 || mb < 1) continue;
      const double m = 0.5 * (ma + mb);
      const double w = count * (m / kSigmaMeanDn) * (m / kSigmaMeanDn);
      const double d = std::log(mb / ma);
      a.emplace_back(o.a, o.a, w), a.emplace_back(o.b, o.b, w);
      a.emplace_back(o.a, o.b, -w), a.emplace_back(o.b, o.a, -w);
      rhs(o.a) += w * d, rhs(o.b) -= w * d;
    }
    const Eigen::VectorXd x =
        SolveNormalEquations(n, &a, 1.0 / (kSigmaLogLevel * kSigmaLogLevel), rhs, 0.0);
    for (int i = 0; i < n; ++i) levels[i][ch] = std::exp(std::clamp(x(i), -kMaxLogGain, kMaxLogGain));
  }
  return levels;
}

// The gains scaled so that the corrected photos are as bright, on average,
// as they came: the levels and fields fix the photos' brightness relative to
// each other only, and with the vignetting removed Seneca's map came out
// 14 % brighter than its photos, its bare soil clipped (3.1 % of the map at
// 250 DN or more in the first band against 0.4 %).
void KeepTheSetsBrightness(const GainInputs& in, std::vector<PhotoGain>* gains) {
  constexpr int kLattice = 16;
  double raw = 0, corrected = 0;
  for (size_t c = 0; c < gains->size(); ++c) {
    const cv::Mat& small = in.set.photos[c].preview;
    const PhotoGain& g = (*gains)[c];
    if (small.empty() || g.field.empty() || !in.b.cameras[c].registered) continue;
    const int k = in.b.cameras[c].intrinsics;
    const Intrinsics& intr = in.b.intrinsics[k];
    for (int j = 0; j < kLattice; ++j) {
      for (int i = 0; i < kLattice; ++i) {
        const double u = intr.width * (i + 0.5) / kLattice, v = intr.height * (j + 0.5) / kLattice;
        const cv::Vec3b p = small.at<cv::Vec3b>(small.rows * (j + 0.5) / kLattice, small.cols * (i + 0.5) / kLattice);
        const double y = Luminance(cv::Vec3d(p[0], p[1], p[2]), cv::Vec3d(1, 1, 1));
        const double field = FieldAt(g.field, static_cast<float>(u * (g.field.cols - 1) / intr.width),
                                     static_cast<float>(v * (g.field.rows - 1) / intr.height));
        raw += y;
        corrected += Luminance(cv::Vec3d(p[0], p[1], p[2]), g.level) * field /
                     in.vignetting[k].Factor(RadiusSquaredAt(intr, u, v));
      }
    }
  }
  if (raw <= 0 || corrected <= 0) return;
  for (PhotoGain& g : *gains) g.level *= raw / corrected;
}

class FieldCompensator : public GainCompensator {
 public:
  std::vector<PhotoGain> Gains(const GainInputs& in) const override {
    const int n = static_cast<int>(in.set.photos.size());
    // The matched pairs leave out neighbours in the next strip, which the
    // gains must agree with all the same.
    const std::vector<PhotoPair> pairs = OverlappingPairs(in.b);
    const std::vector<cv::Vec3d> levels = LogLevels(Overlaps(in, pairs), n);
    const std::vector<cv::Mat1f> fields = Fields(in, pairs, levels);
    std::vector<PhotoGain> gains(n);
    for (int i = 0; i < n; ++i) gains[i].level = levels[i], gains[i].field = fields[i];
    KeepTheSetsBrightness(in, &gains);
    return gains;
  }
};

}  // namespace

std::unique_ptr<GainCompensator> MakeFieldCompensator() { return std::make_unique<FieldCompensator>(); }

}  // namespace fleetmap::imaging
