#include "imaging/mosaic/features/homography.h"

#include <cmath>

namespace fleetmap::imaging {

cv::Point2d Apply(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

double LocalScale(const cv::Matx33d& h, cv::Point2d p) {
  const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
  const cv::Point2d q = Apply(h, p);
  const cv::Matx22d j((h(0, 0) - q.x * h(2, 0)) / w, (h(0, 1) - q.x * h(2, 1)) / w,
                      (h(1, 0) - q.y * h(2, 0)) / w, (h(1, 1) - q.y * h(2, 1)) / w);
  const double det = cv::determinant(j);
  return std::copysign(std::sqrt(std::fabs(det)), det);
}

bool PlausibleBetweenNadirPhotos(const cv::Matx33d& h, double width, double height) {
  const cv::Point2d points[5] = {{width / 2, height / 2}, {0, 0}, {width, 0}, {0, height},
                                 {width, height}};
  const double w_centre = h(2, 0) * points[0].x + h(2, 1) * points[0].y + h(2, 2);
  for (const cv::Point2d& p : points) {
    const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
    if (!(w * w_centre > 0)) return false;
    const double s = LocalScale(h, p);
    if (!(s >= 1.0 / kMaxPairScale && s <= kMaxPairScale)) return false;
  }
  return true;
}

}  // namespace fleetmap::imaging
