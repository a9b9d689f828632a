#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include <cpl_string.h>
#include <gdal_priv.h>

namespace fleetmap::imaging {

/// Throws fleetmap::Error (exit 3) for a raster that cannot be written:
/// the path, what failed, and GDAL's last message.
[[noreturn]] void FailRaster(const std::filesystem::path& path, const std::string& what);

/// The creation options of fleetmap's Cloud Optimized GeoTIFFs: `compress`
/// (ZSTD at level 1, DEFLATE at level 1, LZW or NONE) with the predictor
/// for integer (2) or floating-point (3) samples, `block_px` tiles, BigTIFF
/// when needed, all cores.
CPLStringList CogOptions(const std::string& compress, int block_px, bool floating_point);

/// The creation options of a tiled GeoTIFF (`block_px` tiles, BigTIFF when
/// needed), for a caller to add its own to.
CPLStringList TiledOptions(int block_px);

/// Copies `staged` (a temporary GeoTIFF at `staged_path`) into the Cloud
/// Optimized GeoTIFF `path` with `options`, then closes and removes the
/// staged file. On failure throws as FailRaster with `what`, the staged
/// file left for the staged folder it is in to go with the error (a full
/// disk is worded before anything is removed).
void CopyToCog(std::unique_ptr<GDALDataset> staged, const std::filesystem::path& staged_path,
               const std::filesystem::path& path, const CPLStringList& options,
               const std::string& what);

/// Caps GDAL's block cache while it lives (restoring it after): rasters
/// written once, in order, need only a few rows of blocks in memory.
class ScopedGdalCacheLimit {
 public:
  explicit ScopedGdalCacheLimit(long long max_bytes);
  ~ScopedGdalCacheLimit();
  ScopedGdalCacheLimit(const ScopedGdalCacheLimit&) = delete;
  ScopedGdalCacheLimit& operator=(const ScopedGdalCacheLimit&) = delete;

 private:
  long long old_;
};

}  // namespace fleetmap::imaging
