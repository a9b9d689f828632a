#include "imaging/capture/photo_effects.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {
namespace {

constexpr int kNoiseSize = 1024;  // power of two

// A fixed table of unit Gaussian noise; each shot reads it from its own
// random offset, which is as good as fresh noise for a photo and ten times
// cheaper than drawing 3.7 million normals.
const cv::Mat& NoiseTable() {
  static const cv::Mat table = [] {
    cv::Mat t(kNoiseSize, kNoiseSize, CV_32FC3);
    cv::RNG rng(0x5EED);
    rng.fill(t, cv::RNG::NORMAL, 0.0, 1.0);
    return t;
  }();
  return table;
}

}  // namespace

ShotVariation DrawVariation(const CaptureOptions& o, std::uint64_t seed) {
  cv::RNG rng(seed);
  ShotVariation v;
  v.exposure_gain = std::exp(rng.gaussian(o.exposure_sigma));
  for (int c = 0; c < 3; ++c) v.white_balance[c] = std::exp(rng.gaussian(o.white_balance_sigma));
  v.noise_seed = rng.next() | 1u;
  return v;
}

void ApplyCameraEffects(const CaptureOptions& o, const ShotVariation& v, cv::Vec2d blur_px,
                        cv::Mat* bgr) {
  CV_Assert(bgr->type() == CV_8UC3);
  const double blur = std::hypot(blur_px[0], blur_px[1]);
  if (blur > 0.3) {
    // A line kernel along the image motion, anti-aliased.
    const int half = static_cast<int>(std::ceil(blur / 2)) + 1;
    cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
    const int taps = 4 * half + 1;
    for (int i = 0; i < taps; ++i) {
      const double s = (static_cast<double>(i) / (taps - 1) - 0.5);
      const double x = half + s * blur_px[0], y = half + s * blur_px[1];
      const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      const double ax = x - x0, ay = y - y0;
      kernel.at<float>(y0, x0) += static_cast<float>((1 - ax) * (1 - ay));
      kernel.at<float>(y0, x0 + 1) += static_cast<float>(ax * (1 - ay));
      kernel.at<float>(y0 + 1, x0) += static_cast<float>((1 - ax) * ay);
      kernel.at<float>(y0 + 1, x0 + 1) += static_cast<float>(ax * ay);
    }
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(*bgr, *bgr, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  }
  const int w = bgr->cols, h = bgr->rows;
  const float cx = w / 2.0f, cy = h / 2.0f, inv_rmax2 = 1.0f / (cx * cx + cy * cy);
  const cv::Mat& noise = NoiseTable();
  cv::RNG rng(v.noise_seed);
  const int ox = rng.uniform(0, kNoiseSize), oy = rng.uniform(0, kNoiseSize);
  const float read = static_cast<float>(o.noise_sigma_dn);
  const float shot = static_cast<float>(o.shot_noise);
  // Noise sigma by signal level (read and photon noise), tabulated.
  float sigma_lut[512];
  for (int i = 0; i < 512; ++i) sigma_lut[i] = std::sqrt(read * read + shot * shot * i);
  float gain[3];
  for (int c = 0; c < 3; ++c) gain[c] = static_cast<float>(v.exposure_gain * v.white_balance[c]);
  std::vector<float> dx2(w);
  for (int x = 0; x < w; ++x) dx2[x] = (x + 0.5f - cx) * (x + 0.5f - cx);
  const float vignetting = static_cast<float>(o.vignetting);
  for (int y = 0; y < h; ++y) {
    cv::Vec3b* row = bgr->ptr<cv::Vec3b>(y);
    const cv::Vec3f* n = noise.ptr<cv::Vec3f>((y + oy) & (kNoiseSize - 1));
    const float dy2 = (y + 0.5f - cy) * (y + 0.5f - cy);
    for (int x = 0; x < w; ++x) {
      const float r2 = (dx2[x] + dy2) * inv_rmax2;
      const float vig = 1.0f - vignetting * r2 * (2.0f - r2);
      const cv::Vec3f& nz = n[(x + ox) & (kNoiseSize - 1)];
      for (int c = 0; c < 3; ++c) {
        const float signal = row[x][c] * gain[c] * vig;
        const int level = std::clamp(static_cast<int>(signal), 0, 511);
        row[x][c] = cv::saturate_cast<uchar>(signal + sigma_lut[level] * nz[c]);
      }
    }
  }
}

}  // namespace fleetmap::imaging
