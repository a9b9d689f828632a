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
/// ... and stands out by this ratio (PhaseShift's peak_ratio). Unrelated
/// 48 x 48 px patches of Seneca's map (20 000 pairs of patches 200 px or
/// more apart) reach a response of 0.1 in 48 % of cases and 0.3 in 8 %, so
/// the response alone does not tell a measured shift on a real field; their
/// peak ratio is under 1.54 in 99 % of 5 000 pairs and under 2 in all,
/// while views of the same ground, shifted, blurred by 1 px and noisy, are
/// over 4.5 in 99 %. It asks for texture finer than a few pixels: views of
/// noise blurred over 3 px, shifted and noisy, pass in only 30 %, so that
/// a plain field is not measured (the count of samples measured says so).
constexpr double kMinPeakRatio = 2.0;

/// The misalignment of two views of the same ground (kSeamPatch x
/// kSeamPatch, PhaseShift): the length of their shift in pixels, or -1 when
/// no shift was measured (kMinSeamResponse, kMinPeakRatio).
double SeamShiftPx(const cv::Mat& a, const cv::Mat& b, const cv::Mat& hann);

}  // namespace fleetmap::imaging
