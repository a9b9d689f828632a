#pragma once
// The bundle adjustment's Ceres cost functions: a tie point's and a ground
// control point's reprojection, and the priors on the geotags, the tilt,
// the points' heights and the focal length.
#include <ceres/rotation.h>

#include <Eigen/Core>

#include "imaging/mosaic/photo_set.h"
#include "imaging/mosaic/projection.h"

namespace fleetmap::imaging::bundle {

constexpr double kTiltSigmaRad = 0.2;
constexpr double kFocalSigma = 0.05;  // relative prior on the focal length
/// How far a tie point's height may stray from the common plane before its
/// prior weighs as much as one pixel of reprojection: only the gauge (the
/// plane and the mean of the heights are one unknown); the photos' parallax
/// decides each height.
constexpr double kPointHeightSigmaM = 2.0;

/// A tie point's observation; its ground point on the plane, or with
/// `kFreeHeight` its height above the plane too (p[2]).
template <bool kFreeHeight>
struct ReprojectionError {
  ReprojectionError(double u, double v, double aspect, double cx, double cy)
      : u(u), v(v), aspect(aspect), cx(cx), cy(cy) {}
  template <typename T>
  bool operator()(const T* aa, const T* c, const T* intr, const T* z, const T* p, T* r) const {
    const T world[3] = {p[0], p[1], kFreeHeight ? z[0] + p[2] : z[0]};
    T px[2];
    if (!ProjectToPixel(aa, c, intr, aspect, cx, cy, world, px)) return false;
    r[0] = px[0] - T(u);
    r[1] = px[1] - T(v);
    return true;
  }
  double u, v, aspect, cx, cy;
};

struct GcpError {
  GcpError(const GcpObservation& o, double aspect, double cx, double cy)
      : o(o), aspect(aspect), cx(cx), cy(cy) {}
  template <typename T>
  bool operator()(const T* aa, const T* c, const T* intr, T* r) const {
    const T world[3] = {T(o.world.x()), T(o.world.y()), T(o.world.z())};
    T px[2];
    if (!ProjectToPixel(aa, c, intr, aspect, cx, cy, world, px)) return false;
    r[0] = px[0] - T(o.u_px);
    r[1] = px[1] - T(o.v_px);
    return true;
  }
  GcpObservation o;
  double aspect, cx, cy;
};

struct GpsPrior {
  GpsPrior(const Eigen::Vector3d& gps, double sh, double sv) : gps(gps), sh(sh), sv(sv) {}
  template <typename T>
  bool operator()(const T* c, T* r) const {
    r[0] = (c[0] - T(gps.x())) / T(sh);
    r[1] = (c[1] - T(gps.y())) / T(sh);
    r[2] = sv > 0 ? (c[2] - T(gps.z())) / T(sv) : T(0);  // sv 0: no altitude
    return true;
  }
  Eigen::Vector3d gps;
  double sh, sv;
};

/// The optical axis points roughly down: the world x, y of the camera's z
/// axis are small.
struct TiltPrior {
  template <typename T>
  bool operator()(const T* aa, T* r) const {
    const T minus[3] = {-aa[0], -aa[1], -aa[2]};  // camera -> world
    const T z[3] = {T(0), T(0), T(1)};
    T w[3];
    ceres::AngleAxisRotatePoint(minus, z, w);
    r[0] = w[0] / T(kTiltSigmaRad);
    r[1] = w[1] / T(kTiltSigmaRad);
    return true;
  }
};

struct PointHeightPrior {
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = p[2] / T(kPointHeightSigmaM);
    return true;
  }
};

struct FocalPrior {
  explicit FocalPrior(double f0) : f0(f0) {}
  template <typename T>
  bool operator()(const T* intr, T* r) const {
    r[0] = (intr[0] - T(f0)) / T(kFocalSigma * f0);
    return true;
  }
  double f0;
};

}  // namespace fleetmap::imaging::bundle
