#pragma once
#include <filesystem>
#include <string>

namespace fleetmap::imaging {

/// Which band of the photos is which (mosaic.band_order), as stored in the
/// map's first three bands: RGB, a consumer camera; NGB, a camera
/// converted to near-infrared in its red channel behind a blue filter
/// (green and blue kept); RGN, near-infrared in the third band; NRG,
/// colour-infrared (near-infrared, red, green).
enum class BandOrder { kRgb, kNgb, kRgn, kNrg };

/// "RGB", "NGB", "RGN" or "NRG"; false for anything else.
bool ParseBandOrder(const std::string& text, BandOrder* order);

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
