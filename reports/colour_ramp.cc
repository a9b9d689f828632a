#include "reports/colour_ramp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fleetmap::reports {
namespace {

struct Stop {
  unsigned char r, g, b;
};
// ColorBrewer RdYlGn, five classes, evenly spaced.
constexpr Stop kRamp[] = {{215, 25, 28}, {253, 174, 97}, {255, 255, 191}, {166, 217, 106}, {26, 150, 65}};
constexpr int kStops = sizeof(kRamp) / sizeof(kRamp[0]);

}  // namespace

cv::Mat ColourIndex(const cv::Mat& index, double low, double high) {
  CV_Assert(index.type() == CV_32F);
  cv::Mat out(index.size(), CV_8UC4, cv::Scalar(0, 0, 0, 0));
  const double span = high > low ? high - low : 1.0;
  for (int y = 0; y < index.rows; ++y) {
    const float* in = index.ptr<float>(y);
    cv::Vec4b* px = out.ptr<cv::Vec4b>(y);
    for (int x = 0; x < index.cols; ++x) {
      if (!std::isfinite(in[x])) continue;
      const double t = std::clamp((in[x] - low) / span, 0.0, 1.0) * (kStops - 1);
      const int k = std::min(static_cast<int>(t), kStops - 2);
      const double f = t - k;
      const Stop& a = kRamp[k];
      const Stop& b = kRamp[k + 1];
      px[x] = cv::Vec4b(cv::saturate_cast<uchar>(a.b + f * (b.b - a.b)),
                        cv::saturate_cast<uchar>(a.g + f * (b.g - a.g)),
                        cv::saturate_cast<uchar>(a.r + f * (b.r - a.r)), 255);
    }
  }
  return out;
}

std::string RampCss() {
  std::string css = "linear-gradient(to right";
  for (int k = 0; k < kStops; ++k) {
    char stop[32];
    std::snprintf(stop, sizeof(stop), ", #%02x%02x%02x %d%%", kRamp[k].r, kRamp[k].g, kRamp[k].b,
                  100 * k / (kStops - 1));
    css += stop;
  }
  return css + ")";
}

}  // namespace fleetmap::reports
