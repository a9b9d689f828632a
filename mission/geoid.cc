#include "mission/geoid.h"

#include <ogr_spatialref.h>

#include "core/error.h"
#include "core/text_format.h"

namespace fleetmap::mission {
namespace {

constexpr const char* kGrid = "the EGM96 geoid grid (egm96_15.gtx, Debian's proj-data: run scripts/setup)";

OGRSpatialReference Srs(const char* definition) {
  OGRSpatialReference srs;
  if (srs.SetFromUserInput(definition) != OGRERR_NONE) {
    throw Error(ErrorSource::kGeodesy, std::string("PROJ does not know ") + definition + " (is proj-data installed?)", ExitCode::kIo);
  }
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // lon, lat
  return srs;
}

}  // namespace

Geoid::Geoid() {
  // WGS84 with EGM96 heights to WGS84 with ellipsoidal heights. No
  // ballpark: without the grid PROJ would drop the geoid and say nothing.
  const OGRSpatialReference from = Srs("EPSG:4326+5773"), to = Srs("EPSG:4979");
  OGRCoordinateTransformationOptions options;
  options.SetBallparkAllowed(false);
  to_ellipsoid_.reset(OGRCreateCoordinateTransformation(&from, &to, options),
                      [](OGRCoordinateTransformation* p) { OGRCoordinateTransformation::DestroyCT(p); });
  if (!to_ellipsoid_) throw Error(ErrorSource::kGeodesy, std::string("PROJ cannot use ") + kGrid, ExitCode::kIo);
}

std::vector<double> Geoid::UndulationsM(const std::vector<LatLon>& at) const {
  std::vector<double> x, y, z(at.size(), 0.0);
  for (const LatLon& p : at) {
    x.push_back(p.lon_deg);
    y.push_back(p.lat_deg);
  }
  std::vector<int> ok(at.size(), 0);
  const bool all = at.empty() || to_ellipsoid_->Transform(static_cast<int>(at.size()), x.data(),
                                                          y.data(), z.data(), ok.data());
  for (size_t i = 0; i < at.size(); ++i) {
    if (!all || !ok[i]) {
      throw Error(ErrorSource::kGeodesy, "PROJ cannot apply " + std::string(kGrid) + " at " +
                                 Fixed(at[i].lat_deg, 6) + ", " + Fixed(at[i].lon_deg, 6), ExitCode::kIo);
    }
  }
  return z;
}

}  // namespace fleetmap::mission
