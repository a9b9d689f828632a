#pragma once
#include <opencv2/core.hpp>
#include <string>

namespace fleetmap::reports {

/// The vegetation index in colour, as the report shows it: ColorBrewer's
/// RdYlGn ramp from `low` (red: bare soil) to `high` (green: dense crop),
/// clamped outside; NaN (no data) is transparent. `index` is CV_32F; the
/// result is BGRA.
cv::Mat ColourIndex(const cv::Mat& index, double low, double high);

/// The same ramp as a CSS linear-gradient, left to right, for the legend.
std::string RampCss();

}  // namespace fleetmap::reports
