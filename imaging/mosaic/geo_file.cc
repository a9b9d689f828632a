#include "imaging/mosaic/geo_file.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/input_file.h"
#include "mission/geo_frame.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

// The UTM frame a CRS line names, or none for EPSG:4326 (degrees).
// `known` is false for a CRS fleetmap does not read.
std::optional<mission::GeoFrame> FrameOf(const std::string& crs, bool* known) {
  *known = true;
  int epsg = 0;
  if (crs.rfind("EPSG:", 0) == 0 || crs.rfind("epsg:", 0) == 0) {
    epsg = std::atoi(crs.c_str() + 5);
  } else if (crs.rfind("WGS84 UTM ", 0) == 0 && crs.size() > 11) {
    const int zone = std::atoi(crs.c_str() + 10);
    const char h = static_cast<char>(std::toupper(static_cast<unsigned char>(crs.back())));
    if (h == 'N' || h == 'S') epsg = (h == 'N' ? 32600 : 32700) + zone;
  }
  if (epsg == 4326) return std::nullopt;
  const int zone = epsg % 100;
  if ((epsg / 100 == 326 || epsg / 100 == 327) && zone >= 1 && zone <= 60) {
    return mission::GeoFrame::ForZone(zone, epsg / 100 == 326);
  }
  *known = false;
  return std::nullopt;
}

}  // namespace

std::map<std::string, Geotag> ReadGeoFile(const std::filesystem::path& path,
                                          std::vector<std::string>* warnings) {
  std::map<std::string, Geotag> out;
  RequireInputFileIfPresent(path, kMaxSidecarFileBytes, "the geo file", ErrorSource::kMosaic);
  std::ifstream in(path);
  if (path.empty() || !in) return out;
  const std::string file = path.filename().string();
  std::string line;
  std::getline(in, line);
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a BOM, as ODM strips it
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  bool known = false;
  const std::optional<mission::GeoFrame> utm = FrameOf(line, &known);
  if (!known) {
    warnings->push_back(file + ": CRS '" + Printable(line, 80) +
                        "' is not one fleetmap reads (EPSG:4326, EPSG:326zz or 327zz, WGS84 UTM "
                        "zzN); the geotags come from EXIF");
    return out;
  }
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    std::istringstream s(line);
    std::string image;
    double x = NAN, y = NAN;
    if (!(s >> image >> x >> y) || !std::isfinite(x) || !std::isfinite(y)) {
      warnings->push_back(file + ":" + std::to_string(n) +
                          ": not 'image x y [z [yaw pitch roll]]'; line ignored");
      continue;
    }
    Geotag t;
    if (utm) {
      if (std::abs(x) > 1e7 || std::abs(y) > 2e7) {
        warnings->push_back(file + ":" + std::to_string(n) + ": not a UTM point; line ignored");
        continue;
      }
      const mission::LatLon ll = utm->ToLatLon({x, y});
      t.lat_deg = ll.lat_deg;
      t.lon_deg = ll.lon_deg;
    } else {
      t.lon_deg = x;
      t.lat_deg = y;
    }
    double z = NAN, yaw = NAN;
    t.has_altitude = static_cast<bool>(s >> z) && std::isfinite(z);
    t.alt_m = t.has_altitude ? z : 0.0;
    t.has_heading = static_cast<bool>(s >> yaw) && std::isfinite(yaw);
    t.heading_deg = t.has_heading ? yaw : 0.0;
    out[image] = t;
  }
  return out;
}

}  // namespace fleetmap::imaging
