#pragma once
#include <vector>

#include "mission/polygon.h"

namespace fleetmap::mission {

/// z of (a - o) x (b - o): > 0 when o, a, b turn counter-clockwise.
double Cross(const Utm& o, const Utm& a, const Utm& b);

/// Convex hull of the points, counter-clockwise, without collinear points
/// (Andrew's monotone chain).
std::vector<Utm> ConvexHull(std::vector<Utm> points);

/// Distance from point p to segment ab, m.
double PointSegmentDistanceM(const Utm& p, const Utm& a,
                             const Utm& b);

/// Whether p is inside the ring (even-odd rule; a point on an edge may fall
/// either way).
bool InsideRing(const Utm& p, const Ring& ring);

/// Distance from point p to the area the ring bounds (0 inside), m.
double PointRingDistanceM(const Utm& p, const Ring& ring);

/// Distance between segments ab and cd (0 when they touch or cross), m.
double SegmentSegmentDistanceM(const Utm& a, const Utm& b,
                               const Utm& c, const Utm& d);

/// Distance from segment ab to the area the ring bounds (0 when the segment
/// enters it), m.
double SegmentRingDistanceM(const Utm& a, const Utm& b,
                            const Ring& ring);

}  // namespace fleetmap::mission
