#pragma once
#include <memory>
#include <string>
#include <vector>

#include "mission/geo_frame.h"

class OGRGeometry;

namespace fleetmap::mission {

/// A closed ring of UTM vertices, stored open (the first vertex is not
/// repeated at the end).
using Ring = std::vector<Utm>;

/// A polygon in UTM metres: one outer ring and any number of holes.
struct Polygon {
  Ring outer;
  std::vector<Ring> holes;

  /// Area of the outer ring minus the holes, m^2.
  double AreaM2() const;
  /// Length of every ring, m.
  double PerimeterM() const;
};

/// Axis-aligned bounds in UTM metres.
struct Box {
  Utm min{0, 0};
  Utm max{0, 0};
  double WidthM() const { return max.x() - min.x(); }
  double HeightM() const { return max.y() - min.y(); }
};

/// Shoelace area; positive when counter-clockwise, m^2.
double SignedAreaM2(const Ring& ring);

/// Which way a ring runs, seen from above (east right, north up).
enum class Winding { kCounterClockwise, kClockwise };
/// The right-hand rule of RFC 7946 §3.1.6 and KML: outer rings
/// counter-clockwise, holes clockwise.
inline constexpr Winding kOuterWinding = Winding::kCounterClockwise;
inline constexpr Winding kHoleWinding = Winding::kClockwise;
/// `ring` running the way asked: reversed when it runs the other way.
Ring Wound(const Ring& ring, Winding winding);
/// Closed length of the ring, m.
double RingLengthM(const Ring& ring);
/// Bounds of a ring (empty ring -> zero box).
Box BoundsOf(const Ring& ring);

/// Why a ring cannot be a polygon boundary ("" when it can): fewer than 3
/// distinct vertices, non-finite coordinates, zero area, self-intersection.
std::string RingProblem(const Ring& ring);

/// Conversions to and from OGR geometry (GEOS does the boolean operations).
std::unique_ptr<OGRGeometry> ToOgr(const Polygon& polygon);
std::unique_ptr<OGRGeometry> ToOgr(const std::vector<Polygon>& polygons);
/// Every polygon of a (multi)polygon or collection; other types are ignored.
std::vector<Polygon> PolygonsOf(const OGRGeometry& geometry);

/// Boolean operations on polygon sets, through GEOS.
std::vector<Polygon> Intersection(const std::vector<Polygon>& a,
                                  const std::vector<Polygon>& b);
std::vector<Polygon> Difference(const std::vector<Polygon>& a,
                                const std::vector<Polygon>& b);
std::vector<Polygon> Union(const std::vector<Polygon>& a,
                           const std::vector<Polygon>& b);
/// Union of every polygon of the set (GEOS unary union), valid even when the
/// inputs touch or overlap.
std::vector<Polygon> UnionAll(const std::vector<Polygon>& polygons);
/// Total area of a polygon set, m^2.
double AreaM2(const std::vector<Polygon>& polygons);

}  // namespace fleetmap::mission
