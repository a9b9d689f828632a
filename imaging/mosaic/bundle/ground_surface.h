#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"

namespace fleetmap::imaging {

/// The ground's altitude on a regular grid of nodes in UTM: node (i, j) is
/// at (origin_x + i spacing, origin_y - j spacing), rows north to south.
struct GroundSurface {
  double origin_x = 0, origin_y = 0, spacing_m = 0;
  int cols = 0, rows = 0;
  std::vector<double> z;  ///< cols x rows, row by row
  bool empty() const { return z.empty(); }
  /// Bilinear between the nodes; beyond the grid, its nearest edge.
  double HeightAt(double x, double y) const;
};

/// The ground surface fitted to the block's tie points, and whether the map
/// is orthorectified onto it or onto the bundle's plane.
struct SurfaceFit {
  GroundSurface surface;
  int points = 0;            ///< tie points triangulated and fitted
  double plane_rms_px = 0;   ///< the tie points reprojected on the plane
  double surface_rms_px = 0; ///< ... and on the surface
  double relief_m = 0;       ///< the surface's 98th less its 2nd percentile
  bool used = false;         ///< the map is orthorectified onto it
  std::string reason;        ///< why it is or is not, in words
};

/// The surface reprojects the tie points at most this fraction of the
/// plane's error before it is used: over a flat field the two differ only
/// by the tie points' noise.
constexpr double kSurfaceBetter = 0.9;

/// Triangulates every tie point seen by two or more registered photos (the
/// adjusted poses fixed), drops those that reproject worse than 2 px or
/// whose height is uncertain, and fits a smooth grid to their heights:
/// least squares with a second-difference penalty, twice with robust
/// weights. `choice` is "auto" (the surface when it reprojects the tie
/// points better than kSurfaceBetter x the plane), "plane" or "surface".
SurfaceFit FitGroundSurface(const BundleResult& b, GroundChoice choice);

/// Writes the surface as a single-band float32 Cloud Optimized GeoTIFF in
/// `epsg`, each node the centre of its pixel.
void WriteGroundSurface(const GroundSurface& s, int epsg, const std::string& compress,
                        const std::filesystem::path& path);

}  // namespace fleetmap::imaging
