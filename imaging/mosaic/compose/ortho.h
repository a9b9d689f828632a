#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/bundle/ground_surface.h"
#include "imaging/mosaic/compose/ortho_result.h"
#include "imaging/mosaic/compose/photo_cache.h"
#include "imaging/mosaic/compose/vignetting.h"
#include "imaging/imaging_options.h"
#include "imaging/mosaic/photo_set.h"
#include "mission/polygon.h"
#include "core/progress.h"

namespace fleetmap::imaging {

/// Projects every registered photo onto the ground (the plane of `b`, or
/// `ground` when given) at the output GSD
/// (`options.gsd_m`, or the photos' median GSD), choosing for each ground
/// pixel the photo whose nadir is nearest (a Voronoi seam) and feathering
/// across seams over `options.feather_m`, with exposure compensation;
/// composes block by block into a temporary tiled GeoTIFF and converts it
/// to a Cloud Optimized GeoTIFF (RGBA, alpha = data, EPSG of `epsg`,
/// overviews, `options.compress`). `clip` bounds the canvas; coverage is
/// measured over `area` when given. Throws fleetmap::Error (exit 3) naming
/// the file when GDAL cannot write it.
OrthoResult WriteOrthomosaic(const PhotoSet& set, const BundleResult& b,
                             const GroundSurface* ground, const std::vector<PhotoPair>& pairs, const MosaicOptions& options,
                             PhotoCache& cache,
                             const std::optional<mission::Box>& clip,
                             const std::vector<mission::Polygon>& area, int epsg,
                             const std::filesystem::path& path, const ProgressFn& progress = {});

}  // namespace fleetmap::imaging
