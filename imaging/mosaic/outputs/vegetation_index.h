#pragma once
#include <filesystem>
#include <string>

#include "imaging/imaging_options.h"

namespace fleetmap::imaging {

/// What the vegetation-index map holds.
struct VegetationIndex {
  std::string index;        ///< "VARI" (visible bands) or "NDVI"
  std::string formula;      ///< in the bands as named
  double p2 = 0, p50 = 0, p98 = 0;  ///< percentiles over the pixels with data
  long long pixels = 0;     ///< with data
  double gsd_m = 0;         ///< its resolution
  double time_s = 0;
};

/// The vegetation index of `mosaic` (fleetmap's RGBA COG) into `path`: a
/// single-band float32 Cloud Optimized GeoTIFF on the map's grid coarsened
/// by the whole factor that brings it nearest `gsd_m` (at least 1; the
/// bands averaged over each pixel first, as a coarser sensor sees them),
/// in the map's CRS, NaN (the nodata value) where the map has no data or the
/// index is undefined. NDVI = (NIR - VIS) / (NIR + VIS) where a band is
/// near-infrared (the red band for NRG and RGN, blue for NGB); otherwise
/// VARI = (G - R) / (G + R - B), clamped to [-1, 1]. Throws fleetmap::Error
/// (exit 3) naming the file when it cannot be written.
VegetationIndex WriteVegetationIndex(const std::filesystem::path& mosaic, BandOrder order,
                                     double gsd_m, const std::string& compress, int block_px,
                                     const std::filesystem::path& path);

}  // namespace fleetmap::imaging
