#pragma once
#include <vector>

#include "mission/polygon.h"

namespace fleetmap::planning {

/// z of (a - o) x (b - o): > 0 when o, a, b turn counter-clockwise.
double Cross(const mission::Utm& o, const mission::Utm& a, const mission::Utm& b);

/// Convex hull of the points, counter-clockwise, without collinear points
/// (Andrew's monotone chain).
std::vector<mission::Utm> ConvexHull(std::vector<mission::Utm> points);

/// Distance from point p to segment ab, m.
double PointSegmentDistanceM(const mission::Utm& p, const mission::Utm& a,
                             const mission::Utm& b);

/// Whether p is inside the ring (even-odd rule; a point on an edge may fall
/// either way).
bool InsideRing(const mission::Utm& p, const mission::Ring& ring);

/// Distance between segments ab and cd (0 when they touch or cross), m.
double SegmentSegmentDistanceM(const mission::Utm& a, const mission::Utm& b,
                               const mission::Utm& c, const mission::Utm& d);

/// Distance from segment ab to the area the ring bounds (0 when the segment
/// enters it), m.
double SegmentRingDistanceM(const mission::Utm& a, const mission::Utm& b,
                            const mission::Ring& ring);

}  // namespace fleetmap::planning
