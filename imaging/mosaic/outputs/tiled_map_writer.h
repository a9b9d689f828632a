#pragma once
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

class GDALDataset;

namespace fleetmap::imaging {

/// A map written block by block: a temporary tiled GeoTIFF beside `path`
/// (RGBA, alpha = data) whose overviews are made with the blocks, so that
/// the COG driver copies them instead of reading the whole map again; then
/// converted to the Cloud Optimized GeoTIFF at `path`. Every failure throws
/// fleetmap::Error (exit 3) naming the file (FailRaster).
class TiledMapWriter {
 public:
  /// A `width_px` x `height_px` map of `block_px` tiles whose top-left
  /// corner is (`origin_x`, `origin_y`) in EPSG `epsg`, `gsd_m` a pixel.
  TiledMapWriter(const std::filesystem::path& path, int width_px, int height_px, int block_px,
                 double origin_x, double origin_y, double gsd_m, int epsg);
  ~TiledMapWriter();
  TiledMapWriter(const TiledMapWriter&) = delete;
  TiledMapWriter& operator=(const TiledMapWriter&) = delete;

  /// The overview levels: what BlockPyramid makes of each block.
  size_t overview_levels() const { return factors_.size(); }
  /// Writes a block (BGRA) at pixel (`x`, `y`) and its pyramid into the
  /// overviews.
  void Write(int x, int y, const cv::Mat& bgra, const std::vector<cv::Mat>& pyramid);
  /// Writes out what GDAL holds of the tiles.
  void Flush();
  /// The Cloud Optimized GeoTIFF at `path`, `compress`ed, from the tiles;
  /// the temporary file is removed.
  void ConvertToCog(const std::string& compress);

 private:
  std::filesystem::path path_, tmp_;
  int block_px_;
  std::vector<int> factors_;
  std::unique_ptr<GDALDataset> ds_;
};

}  // namespace fleetmap::imaging
