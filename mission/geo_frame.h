#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>

class OGRCoordinateTransformation;

namespace fleetmap::mission {

/// A WGS84 position in decimal degrees.
struct LatLon {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

/// Planar metres in the frame's UTM projection: x = easting, y = northing.
using Utm = Eigen::Vector2d;

/// WGS84 <-> UTM conversion for one field. The zone is chosen from the field
/// centroid (standard 6-degree zones; the Norway/Svalbard exceptions are not
/// applied, so a field there gets its geometric zone). Conversions go through
/// GDAL/OGR and PROJ. Copies share the underlying transformations; a GeoFrame
/// is not safe to use from several threads at once.
class GeoFrame {
 public:
  /// The frame whose UTM zone and hemisphere contain `centroid`.
  static GeoFrame ForCentroid(const LatLon& centroid);
  /// A frame for UTM zone 1..60, north or south hemisphere.
  static GeoFrame ForZone(int zone, bool north);

  int zone() const { return zone_; }
  bool north() const { return north_; }
  /// EPSG code of the projected CRS: 326zz (north) or 327zz (south).
  int epsg() const { return (north_ ? 32600 : 32700) + zone_; }
  /// "30N", "19S".
  std::string ZoneName() const;
  /// WKT of the projected CRS, for GeoTIFF and GeoPackage outputs.
  std::string Wkt() const;

  Utm ToUtm(const LatLon& p) const;
  LatLon ToLatLon(const Utm& p) const;

 private:
  GeoFrame(int zone, bool north);
  int zone_ = 0;
  bool north_ = true;
  std::shared_ptr<OGRCoordinateTransformation> forward_;
  std::shared_ptr<OGRCoordinateTransformation> inverse_;
};

/// The UTM zone (1..60) of a longitude in degrees.
int UtmZoneOf(double lon_deg);

}  // namespace fleetmap::mission
