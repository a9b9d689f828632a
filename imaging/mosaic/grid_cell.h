#pragma once
#include <algorithm>
#include <opencv2/core.hpp>

namespace fleetmap::imaging {

/// The cell of a `cols` x `rows` grid over a `width` x `height` image that
/// point `p` falls in (row-major; points outside go to the nearest cell).
/// Features are spread over a photo by taking them cell by cell.
inline int GridCell(cv::Point2f p, int width, int height, int cols, int rows) {
  const int cx = std::clamp(static_cast<int>(p.x * cols / std::max(1, width)), 0, cols - 1);
  const int cy = std::clamp(static_cast<int>(p.y * rows / std::max(1, height)), 0, rows - 1);
  return cy * cols + cx;
}

}  // namespace fleetmap::imaging
