#include "mission/geo_frame.h"

#include <ogr_spatialref.h>

#include <cmath>

#include "core/error.h"

namespace fleetmap::mission {
namespace {

OGRSpatialReference MakeSrs(int epsg) {
  OGRSpatialReference srs;
  if (srs.importFromEPSG(epsg) != OGRERR_NONE) {
    throw Error(ErrorSource::kGeodesy, "PROJ does not know EPSG:" + std::to_string(epsg) +
                               " (is proj-data installed?)");
  }
  // Always (lon, lat) / (easting, northing) order, whatever the CRS says.
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

std::shared_ptr<OGRCoordinateTransformation> MakeTransform(
    const OGRSpatialReference& from, const OGRSpatialReference& to) {
  std::shared_ptr<OGRCoordinateTransformation> t(
      OGRCreateCoordinateTransformation(&from, &to),
      [](OGRCoordinateTransformation* p) {
        OGRCoordinateTransformation::DestroyCT(p);
      });
  if (!t) throw Error(ErrorSource::kGeodesy, "cannot create a WGS84 <-> UTM transformation");
  return t;
}

}  // namespace

int UtmZoneOf(double lon_deg) {
  double wrapped = std::fmod(lon_deg + 180.0, 360.0);
  if (wrapped < 0) wrapped += 360.0;
  int zone = static_cast<int>(std::floor(wrapped / 6.0)) + 1;
  return zone > 60 ? 60 : zone;
}

GeoFrame GeoFrame::ForCentroid(const LatLon& centroid) {
  if (!std::isfinite(centroid.lat_deg) || !std::isfinite(centroid.lon_deg) ||
      std::abs(centroid.lat_deg) > 84.0) {
    throw Error(ErrorSource::kGeodesy, "field centroid latitude " +
                               std::to_string(centroid.lat_deg) +
                               " deg is outside UTM's range [-84, 84]");
  }
  return GeoFrame(UtmZoneOf(centroid.lon_deg), centroid.lat_deg >= 0.0);
}

GeoFrame GeoFrame::ForZone(int zone, bool north) {
  if (zone < 1 || zone > 60) {
    throw Error(ErrorSource::kGeodesy, "UTM zone " + std::to_string(zone) +
                               " is outside 1..60");
  }
  return GeoFrame(zone, north);
}

GeoFrame::GeoFrame(int zone, bool north) : zone_(zone), north_(north) {
  OGRSpatialReference wgs84 = MakeSrs(4326);
  OGRSpatialReference utm = MakeSrs(epsg());
  forward_ = MakeTransform(wgs84, utm);
  inverse_ = MakeTransform(utm, wgs84);
}

std::string GeoFrame::ZoneName() const {
  return std::to_string(zone_) + (north_ ? "N" : "S");
}

std::string GeoFrame::Wkt() const {
  OGRSpatialReference srs = MakeSrs(epsg());
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

Utm GeoFrame::ToUtm(const LatLon& p) const {
  double x = p.lon_deg, y = p.lat_deg;
  if (!forward_->Transform(1, &x, &y)) {
    throw Error(ErrorSource::kGeodesy, "cannot project lat " + std::to_string(p.lat_deg) +
                               ", lon " + std::to_string(p.lon_deg) +
                               " to UTM " + ZoneName());
  }
  return {x, y};
}

LatLon GeoFrame::ToLatLon(const Utm& p) const {
  double x = p.x(), y = p.y();
  if (!inverse_->Transform(1, &x, &y)) {
    throw Error(ErrorSource::kGeodesy, "cannot unproject UTM " + ZoneName() + " point (" +
                               std::to_string(p.x()) + ", " +
                               std::to_string(p.y()) + ")");
  }
  return {y, x};
}

}  // namespace fleetmap::mission
