#include "imaging/mosaic/compose/vignetting.h"

#include <cmath>
#include <opencv2/core.hpp>

namespace fleetmap::imaging {
namespace {

constexpr double kMaxP = 1.25;  // table range: a little past the corners

// The preview's brightness (mean of the channels) at full-size pixel (u, v).
bool Brightness(const Photo& p, double u, double v, double* out) {
  const cv::Mat& small = p.preview;
  if (small.empty()) return false;
  const double x = u * small.cols / p.width_px - 0.5, y = v * small.rows / p.height_px - 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= small.cols || y0 + 1 >= small.rows) return false;
  const double ax = x - x0, ay = y - y0;
  double sum = 0;
  for (int dy = 0; dy < 2; ++dy) {
    const cv::Vec3b* row = small.ptr<cv::Vec3b>(y0 + dy);
    for (int dx = 0; dx < 2; ++dx) {
      const double w = (dx ? ax : 1 - ax) * (dy ? ay : 1 - ay);
      sum += w * (row[x0 + dx][0] + row[x0 + dx][1] + row[x0 + dx][2]) / 3.0;
    }
  }
  *out = sum;
  return sum > 8.0 && sum < 245.0;  // neither black nor saturated
}

struct Sample {
  double y;       // log(I_a / I_b), less the pair's mean
  double x[3];    // p_a^k - p_b^k, less the pair's mean
};

// Least squares for (b1, b2, b3) over the samples with `use` set.
bool Fit(const std::vector<Sample>& s, const std::vector<char>& use, double b[3]) {
  cv::Matx33d a = cv::Matx33d::zeros();
  cv::Vec3d r(0, 0, 0);
  int n = 0;
  for (size_t k = 0; k < s.size(); ++k) {
    if (!use[k]) continue;
    for (int i = 0; i < 3; ++i) {
      r[i] += s[k].x[i] * s[k].y;
      for (int j = 0; j < 3; ++j) a(i, j) += s[k].x[i] * s[k].x[j];
    }
    ++n;
  }
  if (n < 200) return false;
  for (int i = 0; i < 3; ++i) a(i, i) += 1e-6 * n;  // a weak pull to no vignetting
  cv::Vec3d x;
  if (!cv::solve(a, r, x, cv::DECOMP_CHOLESKY)) return false;
  for (int i = 0; i < 3; ++i) b[i] = x[i];
  return true;
}

}  // namespace

double Vignetting::Factor(double p) const { return std::exp(p * (b1 + p * (b2 + p * b3))); }

double RadiusSquaredAt(const Intrinsics& in, double u, double v) {
  const double dx = u - in.cx, dy = v - in.cy;
  return (dx * dx + dy * dy) / (in.cx * in.cx + in.cy * in.cy);
}

std::vector<Vignetting> EstimateVignetting(const PhotoSet& set, const BundleResult& b,
                                           const std::vector<PhotoPair>& pairs) {
  std::vector<std::vector<Sample>> by_camera(b.intrinsics.size());
  for (const PhotoPair& pr : pairs) {
    const CameraEstimate& ca = b.cameras[pr.a];
    const CameraEstimate& cb = b.cameras[pr.b];
    if (!ca.registered || !cb.registered || ca.intrinsics != cb.intrinsics) continue;
    const Intrinsics& in = b.intrinsics[ca.intrinsics];
    std::vector<Sample> pair;
    constexpr int kGrid = 24;
    for (int i = 0; i <= kGrid; ++i) {
      for (int j = 0; j <= kGrid; ++j) {
        const double u = in.width * i / static_cast<double>(kGrid);
        const double v = in.height * j / static_cast<double>(kGrid);
        const Eigen::Vector2d g = BackProject(b, pr.a, u, v);
        double ub = 0, vb = 0, ia = 0, ib = 0;
        if (!std::isfinite(g.x()) || !ProjectGround(b, pr.b, g.x(), g.y(), &ub, &vb)) continue;
        if (!Brightness(set.photos[pr.a], u, v, &ia) || !Brightness(set.photos[pr.b], ub, vb, &ib)) {
          continue;
        }
        const double pa = RadiusSquaredAt(in, u, v), pb = RadiusSquaredAt(in, ub, vb);
        pair.push_back({std::log(ia / ib), {pa - pb, pa * pa - pb * pb, pa * pa * pa - pb * pb * pb}});
      }
    }
    if (pair.size() < 20) continue;
    Sample mean{0, {0, 0, 0}};
    for (const Sample& s : pair) {
      mean.y += s.y / pair.size();
      for (int k = 0; k < 3; ++k) mean.x[k] += s.x[k] / pair.size();
    }
    for (Sample& s : pair) {
      s.y -= mean.y;
      for (int k = 0; k < 3; ++k) s.x[k] -= mean.x[k];
      by_camera[ca.intrinsics].push_back(s);
    }
  }
  std::vector<Vignetting> out(b.intrinsics.size());
  for (size_t c = 0; c < by_camera.size(); ++c) {
    const std::vector<Sample>& s = by_camera[c];
    std::vector<char> use(s.size(), 1);
    double coef[3] = {0, 0, 0};
    if (!Fit(s, use, coef)) continue;
    double sq = 0;
    for (const Sample& k : s) {
      const double e = k.y - (coef[0] * k.x[0] + coef[1] * k.x[1] + coef[2] * k.x[2]);
      sq += e * e;
    }
    const double sigma = std::sqrt(sq / s.size());
    int kept = 0;
    for (size_t k = 0; k < s.size(); ++k) {
      const double e = s[k].y - (coef[0] * s[k].x[0] + coef[1] * s[k].x[1] + coef[2] * s[k].x[2]);
      use[k] = std::fabs(e) <= 2.5 * sigma;
      kept += use[k];
    }
    if (!Fit(s, use, coef)) continue;
    Vignetting v{coef[0], coef[1], coef[2], kept};
    // A fit that brightens the corners, or darkens them past half, is noise
    // or a scene that fools it (a bright road across every corner): none.
    const double corner = v.Corner();
    if (!(corner > 0.5 && corner <= 1.02)) continue;
    out[c] = v;
  }
  return out;
}

std::vector<float> InverseTable(const Vignetting& v, int bins) {
  std::vector<float> t(bins + 1);
  for (int k = 0; k <= bins; ++k) t[k] = static_cast<float>(1.0 / v.Factor(kMaxP * k / bins));
  return t;
}

}  // namespace fleetmap::imaging
