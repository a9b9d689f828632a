#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "mission/geo_frame.h"

namespace fleetmap::pipeline {

/// A ring of WGS84 vertices, as read from a file or YAML.
using LatLonRing = std::vector<mission::LatLon>;

/// What a field file (GeoJSON, KML, GeoPackage, any OGR vector format)
/// holds, in WGS84.
struct FieldFileContents {
  std::string name;  ///< the boundary feature's `name`, if any
  LatLonRing boundary;
  struct Zone {
    std::string name;
    LatLonRing ring;
  };
  std::vector<Zone> no_fly;
  struct Point {
    std::string name;
    mission::LatLon position;
  };
  std::vector<Point> sites;
};

/// Reads a field file through OGR. The boundary is the polygon feature
/// named `feature` when that is given, else the one whose `role` is
/// "boundary", else the first polygon that is not a no-fly zone. Polygons
/// with `role: no_fly` (or `no_fly: true`), the boundary's holes and other
/// polygons overlapping the boundary are no-fly zones; with `feature`
/// given, polygons apart from it are other fields and are left out, and
/// without it they are an error listing their names (a farm file with
/// several fields: say which). Point features are sites named by their
/// `name`. Throws fleetmap::Error naming the file when it is missing,
/// unreadable, holds no polygon or no feature named `feature`. `layer`
/// empty = every layer.
FieldFileContents ReadFieldFile(const std::filesystem::path& path, const std::string& layer,
                                const std::string& feature = "");

}  // namespace fleetmap::pipeline
