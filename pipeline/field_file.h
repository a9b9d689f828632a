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

/// Reads a field file through OGR. The boundary is the polygon feature whose
/// `role` is "boundary", else the first polygon that is not a no-fly zone;
/// polygons with `role: no_fly` (or `no_fly: true`) and the boundary's holes
/// are no-fly zones; point features are sites named by their `name`. Throws
/// fleetmap::Error naming the file when it is missing, unreadable or holds no
/// polygon. `layer` empty = every layer.
FieldFileContents ReadFieldFile(const std::filesystem::path& path,
                                const std::string& layer);

}  // namespace fleetmap::pipeline
