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
/// views that differ only by the shift. `peak_ratio`, when asked for: the
/// correlation surface's peak over its highest value beyond the 5 x 5
/// pixels around the peak (the primary to secondary peak ratio of particle
/// image velocimetry): a peak that stands out was found, not picked from
/// the noise or from one of the furrows' repeats.
cv::Point2d PhaseShift(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann, double* response,
                       double* peak_ratio = nullptr);

/// A shift is measured when the correlation peak is at least this...
constexpr double kMinSeamResponse = 0.1;
/// ... and stands out by this ratio (PhaseShift's peak_ratio): on a real
/// field the response alone passes unrelated patches as often as not, and a
/// plain field is then left unmeasured (figures in docs/imaging.md, the map's
/// quality).
constexpr double kMinPeakRatio = 2.0;

/// The misalignment of two views of the same ground (kSeamPatch x
/// kSeamPatch, PhaseShift): the length of their shift in pixels, or -1 when
/// no shift was measured (kMinSeamResponse, kMinPeakRatio).
double SeamShiftPx(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann);

}  // namespace fleetmap::imaging
