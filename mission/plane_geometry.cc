#include "mission/plane_geometry.h"

#include <algorithm>
#include <limits>

namespace fleetmap::mission {


double Cross(const Utm& o, const Utm& a, const Utm& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

double PointSegmentDistanceM(const Utm& p, const Utm& a, const Utm& b) {
  const Utm ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = std::clamp(len2 > 0 ? (p - a).dot(ab) / len2 : 0.0, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool InsideRing(const Utm& p, const Ring& r) {
  bool in = false;
  for (size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    if ((r[i].y() > p.y()) != (r[j].y() > p.y()) &&
        p.x() < (r[j].x() - r[i].x()) * (p.y() - r[i].y()) / (r[j].y() - r[i].y()) + r[i].x()) {
      in = !in;
    }
  }
  return in;
}

double PointRingDistanceM(const Utm& p, const Ring& ring) {
  if (ring.empty()) return std::numeric_limits<double>::infinity();
  if (InsideRing(p, ring)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < ring.size(); ++i) {
    best = std::min(best, PointSegmentDistanceM(p, ring[i], ring[(i + 1) % ring.size()]));
  }
  return best;
}

double SegmentSegmentDistanceM(const Utm& a, const Utm& b, const Utm& c, const Utm& d) {
  const double d1 = Cross(c, d, a), d2 = Cross(c, d, b);
  const double d3 = Cross(a, b, c), d4 = Cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return 0.0;
  }
  return std::min({PointSegmentDistanceM(a, c, d), PointSegmentDistanceM(b, c, d),
                   PointSegmentDistanceM(c, a, b), PointSegmentDistanceM(d, a, b)});
}

double SegmentRingDistanceM(const Utm& a, const Utm& b, const Ring& ring) {
  if (ring.empty()) return std::numeric_limits<double>::infinity();
  if (InsideRing(a, ring)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < ring.size() && best > 0; ++i) {
    best = std::min(best, SegmentSegmentDistanceM(a, b, ring[i], ring[(i + 1) % ring.size()]));
  }
  return best;
}

std::vector<Utm> ConvexHull(std::vector<Utm> p) {
  std::sort(p.begin(), p.end(), [](const Utm& a, const Utm& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Utm> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace fleetmap::mission
