#include "imaging/mosaic/compose/seam_shift.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {

namespace {

// The correlation surface's peak over the highest value outside the 5 x 5
// pixels around it (with the surface's wrap-around), from the windowed
// views `wa` and `wb`.
double PeakRatio(const cv::Mat& wa, const cv::Mat& wb) {
  cv::Mat fa, fb, cross;
  cv::dft(wa, fa, cv::DFT_COMPLEX_OUTPUT);
  cv::dft(wb, fb, cv::DFT_COMPLEX_OUTPUT);
  cv::mulSpectrums(fa, fb, cross, 0, true);
  cv::Mat parts[2];
  cv::split(cross, parts);
  cv::Mat magnitude;
  cv::magnitude(parts[0], parts[1], magnitude);
  magnitude += 1e-12;
  parts[0] /= magnitude;
  parts[1] /= magnitude;
  cv::merge(parts, 2, cross);
  cv::Mat surface;
  cv::idft(cross, surface, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  cv::Point at;
  double first = 0;
  cv::minMaxLoc(surface, nullptr, &first, nullptr, &at);
  double second = 0;
  for (int y = 0; y < surface.rows; ++y) {
    const double* row = surface.ptr<double>(y);
    const int dy = std::min(std::abs(y - at.y), surface.rows - std::abs(y - at.y));
    for (int x = 0; x < surface.cols; ++x) {
      const int dx = std::min(std::abs(x - at.x), surface.cols - std::abs(x - at.x));
      if (dx > 2 || dy > 2) second = std::max(second, row[x]);
    }
  }
  return second > 0 ? first / second : 1e9;
}

}  // namespace

cv::Point2d PhaseShift(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann, double* response,
                       double* peak_ratio) {
  // Copies: phaseCorrelate windows its inputs in place.
  cv::Mat ca = a - cv::mean(a)[0], cb = b - cv::mean(b)[0];
  if (peak_ratio) *peak_ratio = PeakRatio(ca.mul(hann), cb.mul(hann));
  return cv::phaseCorrelate(ca, cb, hann, response);
}

double SeamShiftPx(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann) {
  double response = 0, ratio = 0;
  const cv::Point2d shift = PhaseShift(a, b, hann, &response, &ratio);
  return response >= kMinSeamResponse && ratio >= kMinPeakRatio ? std::hypot(shift.x, shift.y)
                                                                 : -1.0;
}

}  // namespace fleetmap::imaging
