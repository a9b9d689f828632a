#include "imaging/seam_shift.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {

double SeamShiftPx(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann) {
  double response = 0;
  const cv::Point2d shift = cv::phaseCorrelate(a, b, hann, &response);
  return response >= 0.1 ? std::hypot(shift.x, shift.y) : -1.0;
}

}  // namespace fleetmap::imaging
