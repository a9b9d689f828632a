#pragma once
#include <vector>

#include "mission/polygon.h"

namespace fleetmap::planning {

/// The field seen along one sweep axis u: every sub-area the negotiation
/// offers is the field between two cut positions c along u (a slab), so any
/// set of ordered cuts divides the field exactly, with no gap and no overlap.
/// Areas come from Sutherland-Hodgman half-plane clipping of every ring,
/// O(vertices) per query, so offers can be searched quickly; polygons for
/// messages and outputs come from GEOS.
class SlabGeometry {
 public:
  /// `field` = the flyable area T0 (holes for no-fly zones). The axis is the
  /// long side of the field's minimum-area bounding rectangle.
  explicit SlabGeometry(std::vector<mission::Polygon> field);
  /// Same with a given axis angle (radians from east).
  SlabGeometry(std::vector<mission::Polygon> field, double axis_angle_rad);

  const std::vector<mission::Polygon>& field() const { return field_; }
  double axis_angle_rad() const { return angle_; }
  /// Position of a point along the axis, m.
  double Project(const mission::Utm& p) const;
  /// Smallest and largest position of the field along the axis, m.
  double min_cut() const { return min_; }
  double max_cut() const { return max_; }
  double TotalAreaM2() const { return total_; }

  /// Area of the field between positions lo and hi, m^2.
  double AreaBetween(double lo, double hi) const;
  /// The cut c >= lo with AreaBetween(lo, c) == area (clamped to the field).
  double CutAbove(double lo, double area_m2) const;
  /// The cut c <= hi with AreaBetween(c, hi) == area (clamped to the field).
  double CutBelow(double hi, double area_m2) const;
  /// Area between lo and hi inside the field's extent (the convex hull of
  /// its outer rings) but not in the field: the notches, no-fly zones and
  /// gaps that a vehicle surveying that slab passes over, m^2 (seed eq. 2's
  /// part of a sub-area outside T0).
  double OutsideBetween(double lo, double hi) const;
  /// The field between lo and hi as polygons (GEOS).
  std::vector<mission::Polygon> Slab(double lo, double hi) const;
  /// Cuts dividing the field into `n` slabs of equal area.
  std::vector<double> EqualCuts(int n) const;

 private:
  double AreaBelow(double c) const;
  void Init();

  std::vector<mission::Polygon> field_;
  double angle_ = 0.0;
  mission::Utm origin_{0, 0};
  mission::Utm u_{1, 0};
  // Rings in axis coordinates (x along u), signed so that the sum of their
  // clipped areas is the field area.
  struct AxisRing {
    std::vector<mission::Utm> points;
    double sign;
    bool hole;
  };
  std::vector<AxisRing> rings_;
  std::vector<mission::Utm> hull_;  // the extent, in axis coordinates
  double min_ = 0.0, max_ = 0.0, total_ = 0.0;
};

/// Angle (radians from east) of the long side of the minimum-area rectangle
/// around the polygons' outer rings.
double LongAxisAngle(const std::vector<mission::Polygon>& polygons);

/// Distance from a point to a polygon set (0 inside), m.
double DistanceToPolygons(const mission::Utm& p,
                          const std::vector<mission::Polygon>& polygons);

}  // namespace fleetmap::planning
