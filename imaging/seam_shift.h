#pragma once
#include <opencv2/core.hpp>

namespace fleetmap::imaging {

/// Side of the square patches, in output pixels, that two photos' views of
/// a seam are compared over.
constexpr int kSeamPatch = 48;

/// The misalignment of two views of the same ground (CV_64F patches of
/// kSeamPatch x kSeamPatch, weighted by `hann`): the length of their phase
/// correlation shift in pixels, or -1 when they do not correlate (response
/// under 0.1).
double SeamShiftPx(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann);

}  // namespace fleetmap::imaging
