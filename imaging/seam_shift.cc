#include "imaging/seam_shift.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {

cv::Point2d PhaseShift(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann, double* response) {
  // Copies: phaseCorrelate windows its inputs in place.
  cv::Mat ca = a - cv::mean(a)[0], cb = b - cv::mean(b)[0];
  return cv::phaseCorrelate(ca, cb, hann, response);
}

double SeamShiftPx(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann) {
  double response = 0;
  const cv::Point2d shift = PhaseShift(a, b, hann, &response);
  return response >= 0.1 ? std::hypot(shift.x, shift.y) : -1.0;
}

}  // namespace fleetmap::imaging
