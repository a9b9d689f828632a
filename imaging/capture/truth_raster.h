#pragma once
#include <filesystem>

#include "imaging/capture/ground_truth.h"
#include "core/progress.h"

namespace fleetmap::imaging {

/// Writes the truth inside `extent` (UTM, snapped outwards to whole metres)
/// as an RGB GeoTIFF at `gsd_m` in the given EPSG code: tiled 512 x 512,
/// JPEG-compressed in YCbCr (quality 92, a tenth of DEFLATE's size), BigTIFF when
/// needed, generated one row of tiles at a time so that memory is bounded
/// by a row of tiles and not by the raster. Throws fleetmap::Error (exit 3)
/// naming the file when GDAL cannot create or write it.
void WriteTruthGeoTiff(const GroundTruth& truth, const mission::Box& extent, double gsd_m,
                       int epsg, const std::filesystem::path& path,
                       const ProgressFn& progress = {});

}  // namespace fleetmap::imaging
