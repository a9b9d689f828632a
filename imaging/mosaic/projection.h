#pragma once
#include <ceres/rotation.h>

namespace fleetmap::imaging {

/// The camera model shared by the bundle adjustment (with Ceres jets) and
/// the orthorectification (with doubles): `angle_axis` rotates world into
/// camera coordinates (OpenCV axes), `center` is the camera centre in the
/// world, `intrinsics` = (f, k1, k2) with fx = f, fy = aspect f, radial
/// distortion x_d = x (1 + k1 r^2 + k2 r^4), principal point (cx, cy).
/// Writes the pixel (from the image's top-left corner) of `world`; returns
/// false when the point is behind the camera.
template <typename T>
bool ProjectToPixel(const T* angle_axis, const T* center, const T* intrinsics, double aspect,
                    double cx, double cy, const T* world, T* pixel) {
  const T d[3] = {world[0] - center[0], world[1] - center[1], world[2] - center[2]};
  T p[3];
  ceres::AngleAxisRotatePoint(angle_axis, d, p);
  if (!(p[2] > T(1e-6))) {
    pixel[0] = T(0);
    pixel[1] = T(0);
    return false;
  }
  const T x = p[0] / p[2], y = p[1] / p[2];
  const T r2 = x * x + y * y;
  const T f = T(1) + intrinsics[1] * r2 + intrinsics[2] * r2 * r2;
  pixel[0] = T(cx) + intrinsics[0] * x * f;
  pixel[1] = T(cy) + intrinsics[0] * T(aspect) * y * f;
  return true;
}

}  // namespace fleetmap::imaging
