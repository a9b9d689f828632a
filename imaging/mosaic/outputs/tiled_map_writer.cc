#include "imaging/mosaic/outputs/tiled_map_writer.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "imaging/gdal_output.h"
#include "imaging/mosaic/outputs/overviews.h"

namespace fleetmap::imaging {

TiledMapWriter::TiledMapWriter(const std::filesystem::path& path, int width_px, int height_px,
                               int block_px, double origin_x, double origin_y, double gsd_m,
                               int epsg)
    : path_(path),
      tmp_(path.parent_path() / ("." + path.filename().string() + ".blocks.tif")),
      block_px_(block_px),
      factors_(OverviewFactors(width_px, height_px, block_px)) {
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  CPLStringList topt = TiledOptions(block_px);
  topt.SetNameValue("PHOTOMETRIC", "RGB");
  topt.SetNameValue("ALPHA", "YES");
  CPLErrorReset();
  ds_.reset(gtiff->Create(tmp_.c_str(), width_px, height_px, 4, GDT_Byte, topt.List()));
  if (!ds_) FailRaster(tmp_, "cannot create the mosaic");
  double gt[6] = {origin_x, gsd_m, 0, origin_y, 0, -gsd_m};
  ds_->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  ds_->SetSpatialRef(&srs);
  if (!factors_.empty() &&
      ds_->BuildOverviews("NONE", static_cast<int>(factors_.size()), factors_.data(), 0, nullptr,
                          nullptr, nullptr) != CE_None) {
    FailRaster(tmp_, "cannot make the overviews");
  }
}

TiledMapWriter::~TiledMapWriter() = default;

void TiledMapWriter::Write(int x, int y, const cv::Mat& bgra, const std::vector<cv::Mat>& pyramid) {
  int bands[4] = {3, 2, 1, 4};  // BGRA -> RGBA
  if (ds_->RasterIO(GF_Write, x, y, bgra.cols, bgra.rows, bgra.data, bgra.cols, bgra.rows,
                    GDT_Byte, 4, bands, 4, static_cast<GSpacing>(bgra.step[0]), 1,
                    nullptr) != CE_None) {
    FailRaster(tmp_, "cannot write a block");
  }
  if (!WriteBlockPyramid(ds_.get(), factors_, pyramid, x, y)) {
    FailRaster(tmp_, "cannot write a block's overviews");
  }
}

void TiledMapWriter::Flush() { ds_->FlushCache(); }

void TiledMapWriter::ConvertToCog(const std::string& compress) {
  CPLStringList copt = CogOptions(compress, block_px_, false);
  copt.SetNameValue("OVERVIEWS", "FORCE_USE_EXISTING");
  CopyToCog(std::move(ds_), tmp_, path_, copt, "cannot write the Cloud Optimized GeoTIFF");
}

}  // namespace fleetmap::imaging
