#include "planning/slab_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mission/plane_geometry.h"

namespace fleetmap::planning {
namespace {

using mission::Polygon;
using mission::Ring;
using mission::Utm;

/// Signed area of the part of `ring` with x <= c (Sutherland-Hodgman).
double ClippedArea(const std::vector<Utm>& ring, double c) {
  const size_t n = ring.size();
  double twice = 0.0;
  Utm prev_out;
  bool have_prev = false;
  Utm first_out;
  auto emit = [&](const Utm& q) {
    if (have_prev) {
      twice += prev_out.x() * q.y() - q.x() * prev_out.y();
    } else {
      first_out = q;
    }
    prev_out = q;
    have_prev = true;
  };
  for (size_t i = 0; i < n; ++i) {
    const Utm& a = ring[i];
    const Utm& b = ring[(i + 1) % n];
    const bool ain = a.x() <= c, bin = b.x() <= c;
    if (ain) emit(a);
    if (ain != bin) {
      const double t = (c - a.x()) / (b.x() - a.x());
      emit(a + t * (b - a));
    }
  }
  if (have_prev) {
    twice += prev_out.x() * first_out.y() - first_out.x() * prev_out.y();
  }
  return 0.5 * twice;
}

}  // namespace

double LongAxisAngle(const std::vector<Polygon>& polygons) {
  std::vector<Utm> pts;
  for (const Polygon& p : polygons) {
    pts.insert(pts.end(), p.outer.begin(), p.outer.end());
  }
  if (pts.empty()) return 0.0;
  const Utm o = pts[0];
  for (Utm& q : pts) q -= o;
  const std::vector<Utm> hull = mission::ConvexHull(pts);
  double best_area = std::numeric_limits<double>::infinity();
  double best_angle = 0.0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Utm e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-9) continue;
    const double a = std::atan2(e.y(), e.x());
    const Utm u(std::cos(a), std::sin(a)), v(-u.y(), u.x());
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const Utm& q : hull) {
      umin = std::min(umin, q.dot(u));
      umax = std::max(umax, q.dot(u));
      vmin = std::min(vmin, q.dot(v));
      vmax = std::max(vmax, q.dot(v));
    }
    const double area = (umax - umin) * (vmax - vmin);
    if (area < best_area - 1e-9) {
      best_area = area;
      best_angle = (umax - umin) >= (vmax - vmin) ? a : a + std::numbers::pi / 2;
    }
  }
  // Normalise to (-pi/2, pi/2] so that the axis is stable.
  while (best_angle > std::numbers::pi / 2) best_angle -= std::numbers::pi;
  while (best_angle <= -std::numbers::pi / 2) best_angle += std::numbers::pi;
  return best_angle;
}

double DistanceToPolygons(const Utm& p, const std::vector<Polygon>& polygons) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& poly : polygons) {
    bool inside = mission::InsideRing(p, poly.outer);
    for (const Ring& h : poly.holes) inside = inside && !mission::InsideRing(p, h);
    if (inside) return 0.0;
    auto ring_distance = [&](const Ring& r) {
      for (size_t i = 0; i < r.size(); ++i) {
        best = std::min(best, mission::PointSegmentDistanceM(p, r[i], r[(i + 1) % r.size()]));
      }
    };
    ring_distance(poly.outer);
    for (const Ring& h : poly.holes) ring_distance(h);
  }
  return best;
}

SlabGeometry::SlabGeometry(std::vector<Polygon> field)
    : field_(std::move(field)) {
  angle_ = LongAxisAngle(field_);
  Init();
}

SlabGeometry::SlabGeometry(std::vector<Polygon> field, double axis_angle_rad)
    : field_(std::move(field)), angle_(axis_angle_rad) {
  Init();
}

void SlabGeometry::Init() {
  u_ = Utm(std::cos(angle_), std::sin(angle_));
  const Utm v(-u_.y(), u_.x());
  origin_ = field_.empty() || field_[0].outer.empty() ? Utm(0, 0)
                                                       : field_[0].outer[0];
  min_ = 1e300;
  max_ = -1e300;
  auto add = [&](const Ring& r, bool hole) {
    AxisRing ar;
    for (const Utm& p : r) {
      const Utm d = p - origin_;
      ar.points.emplace_back(d.dot(u_), d.dot(v));
      min_ = std::min(min_, ar.points.back().x());
      max_ = std::max(max_, ar.points.back().x());
    }
    // Orientation-independent: an outer ring counts +, a hole -.
    const double s = mission::SignedAreaM2(r);
    ar.sign = (hole ? -1.0 : 1.0) * (s >= 0 ? 1.0 : -1.0);
    ar.hole = hole;
    rings_.push_back(std::move(ar));
  };
  for (const Polygon& p : field_) {
    add(p.outer, false);
    for (const Ring& h : p.holes) add(h, true);
  }
  if (rings_.empty()) min_ = max_ = 0.0;
  total_ = AreaBelow(max_ + 1.0);
  std::vector<Utm> outer;
  for (size_t i = 0; i < rings_.size(); ++i) {
    if (!rings_[i].hole) outer.insert(outer.end(), rings_[i].points.begin(), rings_[i].points.end());
  }
  if (outer.size() >= 3) hull_ = mission::ConvexHull(outer);
}

double SlabGeometry::Project(const Utm& p) const { return (p - origin_).dot(u_); }

double SlabGeometry::AreaBelow(double c) const {
  double a = 0.0;
  for (const AxisRing& r : rings_) a += r.sign * ClippedArea(r.points, c);
  return a;
}

double SlabGeometry::AreaBetween(double lo, double hi) const {
  if (hi <= lo) return 0.0;
  return std::max(0.0, AreaBelow(hi) - AreaBelow(lo));
}

double SlabGeometry::OutsideBetween(double lo, double hi) const {
  if (hi <= lo || hull_.size() < 3) return 0.0;
  const double hull = std::abs(ClippedArea(hull_, hi) - ClippedArea(hull_, lo));
  return std::max(0.0, hull - AreaBetween(lo, hi));
}

double SlabGeometry::CutAbove(double lo, double area_m2) const {
  double a = std::max(lo, min_), b = max_;
  if (area_m2 <= 0) return a;
  const double base = AreaBelow(a);
  if (AreaBelow(b) - base <= area_m2) return b;
  for (int i = 0; i < 60 && b - a > 1e-6; ++i) {
    const double m = 0.5 * (a + b);
    (AreaBelow(m) - base < area_m2 ? a : b) = m;
  }
  return 0.5 * (a + b);
}

double SlabGeometry::CutBelow(double hi, double area_m2) const {
  double a = min_, b = std::min(hi, max_);
  if (area_m2 <= 0) return b;
  const double top = AreaBelow(b);
  if (top - AreaBelow(a) <= area_m2) return a;
  for (int i = 0; i < 60 && b - a > 1e-6; ++i) {
    const double m = 0.5 * (a + b);
    (top - AreaBelow(m) < area_m2 ? b : a) = m;
  }
  return 0.5 * (a + b);
}

std::vector<double> SlabGeometry::EqualCuts(int n) const {
  std::vector<double> cuts;
  double lo = min_;
  for (int i = 1; i < n; ++i) {
    lo = CutAbove(lo, total_ / n);
    cuts.push_back(lo);
  }
  return cuts;
}

std::vector<Polygon> SlabGeometry::Slab(double lo, double hi) const {
  lo = std::max(lo, min_ - 1.0);
  hi = std::min(hi, max_ + 1.0);
  if (hi <= lo) return {};
  const Utm v(-u_.y(), u_.x());
  // Wide enough across the axis to contain the whole field.
  double span = 0.0;
  for (const AxisRing& r : rings_) {
    for (const Utm& p : r.points) span = std::max(span, std::abs(p.y()));
  }
  span += 10.0;
  Ring rect{origin_ + lo * u_ - span * v, origin_ + hi * u_ - span * v,
            origin_ + hi * u_ + span * v, origin_ + lo * u_ + span * v};
  return mission::Intersection(field_, {Polygon{rect, {}}});
}

}  // namespace fleetmap::planning
