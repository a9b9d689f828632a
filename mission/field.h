#pragma once
#include <string>
#include <vector>

#include "mission/geo_frame.h"
#include "mission/polygon.h"

namespace fleetmap::mission {

/// A named take-off / landing place.
struct Site {
  std::string name;
  LatLon position;
  Utm utm{0, 0};
};

/// An area nobody may fly over (well, irrigation pivot, building).
struct NoFlyZone {
  std::string name;
  Ring ring;
};

/// `zones` with each group of zones that overlap or touch replaced by one
/// zone, their union (GEOS), named "a + b + ...": the boolean operations of
/// planning need zones apart. Holes a union would enclose are no-fly too.
/// Each merge is described in `merged` (may be null). Zones whose bounds do
/// not overlap are never compared, so 10 000 scattered zones are quick.
std::vector<NoFlyZone> MergeOverlappingZones(const std::vector<NoFlyZone>& zones,
                                             std::vector<std::string>* merged);

/// The surveyed crop field in UTM metres: an outer ring, no-fly zones and the
/// sites vehicles can take off from and land at.
struct Field {
  std::string name;
  double elevation_m = 0.0;  ///< ground height above sea level (EXIF GPS altitudes)
  Ring boundary;
  std::vector<NoFlyZone> no_fly;
  std::vector<Site> sites;

  /// Area inside the boundary, no-fly zones included, m^2.
  double GrossAreaM2() const;
  /// The boundary minus every no-fly zone (GEOS), possibly several pieces.
  std::vector<Polygon> Flyable() const;
  /// Area of Flyable(), m^2.
  double NetAreaM2() const;
  /// Length of the boundary, m.
  double PerimeterM() const;
  Box Bounds() const { return BoundsOf(boundary); }
  /// Geometry problems, one sentence each; empty when the field is usable.
  std::vector<std::string> Problems() const;
  /// The site with this name, or nullptr.
  const Site* FindSite(const std::string& site_name) const;
};

}  // namespace fleetmap::mission
