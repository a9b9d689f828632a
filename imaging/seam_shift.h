#pragma once
#include <opencv2/core.hpp>

namespace fleetmap::imaging {

/// Side of the square patches, in output pixels, that two photos' views of
/// a seam are compared over.
constexpr int kSeamPatch = 48;

/// The shift of view `b` against view `a` (CV_64F, the same size, weighted
/// by `hann`): where b shows what a shows at p is p + shift. Each view
/// without its mean, since the window's envelope, the same in both, would
/// correlate at no shift (on bare soil it outweighed the texture); the
/// inputs are left as they were. `response`: the correlation peak, 1 for
/// views that differ only by the shift.
cv::Point2d PhaseShift(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann, double* response);

/// The misalignment of two views of the same ground (kSeamPatch x
/// kSeamPatch, PhaseShift): the length of their shift in pixels, or -1 when
/// they do not correlate (response under 0.1).
double SeamShiftPx(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann);

}  // namespace fleetmap::imaging
