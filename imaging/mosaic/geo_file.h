#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// OpenDroneMap's geo.txt, which overrides the photos' EXIF geotags: a CRS
/// line (EPSG:4326, a UTM zone as EPSG:326zz / 327zz or "WGS84 UTM 30N"),
/// then `image x y [z [yaw pitch roll [horizontal_accuracy
/// vertical_accuracy]]]`, x = easting or longitude. Returns image name ->
/// geotag (in degrees; `has_altitude` false without z; the heading from
/// yaw). A CRS fleetmap does not read, or a line it cannot, is a warning
/// naming the file and line, and that line (or the file) is left out. An
/// absent file gives an empty map.
std::map<std::string, Geotag> ReadGeoFile(const std::filesystem::path& path,
                                          std::vector<std::string>* warnings);

}  // namespace fleetmap::imaging
