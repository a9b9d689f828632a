#include "imaging/capture/truth_raster.h"

#include <cmath>
#include <gdal_priv.h>
#include <memory>
#include <ogr_spatialref.h>

#include "imaging/gdal_output.h"

namespace fleetmap::imaging {
namespace {

constexpr int kTile = 512;
constexpr int kChunkCols = 16 * kTile;


}  // namespace

void WriteTruthGeoTiff(const GroundTruth& truth, const mission::Box& extent, double gsd_m,
                       int epsg, const std::filesystem::path& path, const ProgressFn& progress) {
  GDALAllRegister();
  const double x0 = std::floor(extent.min.x()), y0 = std::floor(extent.min.y());
  const int width = static_cast<int>(std::ceil((std::ceil(extent.max.x()) - x0) / gsd_m));
  const int height = static_cast<int>(std::ceil((std::ceil(extent.max.y()) - y0) / gsd_m));
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) FailRaster(path, "GDAL has no GTiff driver");
  CPLStringList options = TiledOptions(kTile);
  options.SetNameValue("COMPRESS", "JPEG");
  options.SetNameValue("JPEG_QUALITY", "92");
  options.SetNameValue("PHOTOMETRIC", "YCBCR");
  options.SetNameValue("NUM_THREADS", "ALL_CPUS");
  // Rows of tiles are written once and in order: a small block cache
  // bounds memory by a few rows of tiles, whatever the raster's size.
  const ScopedGdalCacheLimit cache_limit(256ll << 20);
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(
      driver->Create(path.c_str(), width, height, 3, GDT_Byte, options.List()));
  if (!ds) FailRaster(path, "cannot create the GeoTIFF");
  const double top = y0 + height * gsd_m;
  double gt[6] = {x0, gsd_m, 0.0, top, 0.0, -gsd_m};
  // Window corners relative to the truth's origin.
  const double ox = x0 - truth.origin().x(), oy = y0 - truth.origin().y();
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  ds->SetSpatialRef(&srs);
  ds->SetMetadataItem("TIFFTAG_SOFTWARE", "fleetmap");
  ds->SetMetadataItem("TIFFTAG_IMAGEDESCRIPTION", "fleetmap synthetic ground truth");
  const GDALColorInterp interp[3] = {GCI_RedBand, GCI_GreenBand, GCI_BlueBand};
  for (int b = 0; b < 3; ++b) ds->GetRasterBand(b + 1)->SetColorInterpretation(interp[b]);
  int band_map[3] = {3, 2, 1};  // the buffer is BGR
  cv::Mat chunk;
  for (int y = 0; y < height; y += kTile) {
    const int h = std::min(kTile, height - y);
    for (int x = 0; x < width; x += kChunkCols) {
      const int w = std::min(kChunkCols, width - x);
      // Window relative to the truth origin (south-west corner).
      truth.SampleWindow(ox + x * gsd_m, oy + (height - y) * gsd_m, gsd_m, w, h, &chunk);
      if (ds->RasterIO(GF_Write, x, y, w, h, chunk.data, w, h, GDT_Byte, 3, band_map, 3,
                       static_cast<GSpacing>(chunk.step[0]), 1, nullptr) != CE_None) {
        FailRaster(path, "cannot write rows " + std::to_string(y) + ".." + std::to_string(y + h));
      }
    }
    if (progress) progress(y + h, height);
  }
  CPLErrorReset();
  ds->FlushCache();
  if (CPLGetLastErrorType() >= CE_Failure) {
    FailRaster(path, "cannot finish the GeoTIFF");
  }
  ds.reset();
  if (CPLGetLastErrorType() >= CE_Failure) FailRaster(path, "cannot close the GeoTIFF");
}

}  // namespace fleetmap::imaging
