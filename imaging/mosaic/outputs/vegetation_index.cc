#include "imaging/mosaic/outputs/vegetation_index.h"

#include <gdal_priv.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "imaging/gdal_output.h"
#include "core/stopwatch.h"

namespace fleetmap::imaging {
namespace {

// The index of one pixel from its three bands (0..255); NaN when undefined.
float IndexOf(BandOrder order, float b1, float b2, float b3) {
  float num = 0, den = 0;
  switch (order) {
    case BandOrder::kRgb:  // VARI: (G - R) / (G + R - B)
      num = b2 - b1;
      den = b2 + b1 - b3;
      break;
    case BandOrder::kNgb:  // NIR in band 1, blue in band 3
      num = b1 - b3;
      den = b1 + b3;
      break;
    case BandOrder::kRgn:  // red in band 1, NIR in band 3
      num = b3 - b1;
      den = b3 + b1;
      break;
    case BandOrder::kNrg:  // NIR in band 1, red in band 2
      num = b1 - b2;
      den = b1 + b2;
      break;
  }
  if (std::fabs(den) < 1.0f) return NAN;
  return std::clamp(num / den, -1.0f, 1.0f);
}

// The index's raster: a tiled float32 GeoTIFF at `tmp` on the map's grid
// coarsened `factor` times, NaN where there is no index.
std::unique_ptr<GDALDataset> CreateIndexRaster(const std::filesystem::path& tmp, GDALDataset& map,
                                               int factor, int block_px,
                                               const std::string& index) {
  double gt[6];
  map.GetGeoTransform(gt);
  const int w = (map.GetRasterXSize() + factor - 1) / factor;
  const int h = (map.GetRasterYSize() + factor - 1) / factor;
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> ds(
      gtiff->Create(tmp.c_str(), w, h, 1, GDT_Float32, TiledOptions(block_px).List()));
  if (!ds) FailRaster(tmp, "cannot create the vegetation index");
  gt[1] *= factor;
  gt[5] *= factor;
  ds->SetGeoTransform(gt);
  ds->SetSpatialRef(map.GetSpatialRef());
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(NAN);
  band->SetDescription(index.c_str());
  return ds;
}

// The index of each pixel of `rgba` (the map averaged over the coarser
// pixels) into `out`; each finite value counted in `histogram` (0.01 steps).
void IndexRow(BandOrder order, const std::vector<unsigned char>& rgba, std::vector<float>* out,
              std::vector<long long>* histogram, long long* pixels) {
  for (size_t k = 0; k < out->size(); ++k) {
    const unsigned char* p = &rgba[k * 4];
    // Averaged with the pixels without data (zeros) at the map's edge:
    // divided by the alpha, half covered or more has data.
    const float a = p[3] / 255.0f;
    (*out)[k] = p[3] < 128 ? NAN : IndexOf(order, p[0] / a, p[1] / a, p[2] / a);
    if (std::isfinite((*out)[k])) {
      ++(*histogram)[static_cast<size_t>(std::lround(((*out)[k] + 1.0f) * 100.0f))];
      ++*pixels;
    }
  }
}

// The `q` quantile of the index from its histogram.
double Percentile(const std::vector<long long>& histogram, long long pixels, double q) {
  long long seen = 0;
  for (size_t b = 0; b < histogram.size(); ++b) {
    seen += histogram[b];
    if (seen >= q * pixels) return b / 100.0 - 1.0;
  }
  return 1.0;
}

}  // namespace

VegetationIndex WriteVegetationIndex(const std::filesystem::path& mosaic, BandOrder order,
                                     double gsd_m, const std::string& compress, int block_px,
                                     const std::filesystem::path& path) {
  const auto start = std::chrono::steady_clock::now();
  VegetationIndex v;
  v.index = order == BandOrder::kRgb ? "VARI" : "NDVI";
  v.formula = order == BandOrder::kRgb   ? "(G - R) / (G + R - B)"
              : order == BandOrder::kNgb ? "(NIR - B) / (NIR + B)"
                                         : "(NIR - R) / (NIR + R)";
  GDALAllRegister();
  const ScopedGdalCacheLimit cache_limit(256ll << 20);
  std::unique_ptr<GDALDataset> in(
      static_cast<GDALDataset*>(GDALOpen(mosaic.c_str(), GA_ReadOnly)));
  if (!in || in->GetRasterCount() < 4) FailRaster(mosaic, "cannot read the map back");
  const int map_w = in->GetRasterXSize(), map_h = in->GetRasterYSize();
  double gt[6];
  in->GetGeoTransform(gt);
  // At `gsd_m`, the nearest whole multiple of the map's: the bands averaged over each
  // coarser pixel, as a coarser sensor would see them, then the index.
  const int factor = std::max(1, static_cast<int>(std::lround(gsd_m / gt[1])));
  const int w = (map_w + factor - 1) / factor, h = (map_h + factor - 1) / factor;
  v.gsd_m = gt[1] * factor;
  const std::filesystem::path tmp =
      path.parent_path() / ("." + path.filename().string() + ".rows.tif");
  std::unique_ptr<GDALDataset> ds = CreateIndexRaster(tmp, *in, factor, block_px, v.index);
  GDALRasterBand* band = ds->GetRasterBand(1);
  std::vector<long long> histogram(201, 0);
  std::vector<unsigned char> rgba;
  std::vector<float> out;
  for (int y0 = 0; y0 < h; y0 += block_px) {
    const int rows = std::min(block_px, h - y0);
    const int src_y = y0 * factor, src_rows = std::min(map_h - src_y, rows * factor);
    rgba.resize(static_cast<size_t>(w) * rows * 4);
    out.resize(static_cast<size_t>(w) * rows);
    int bands[4] = {1, 2, 3, 4};
    GDALRasterIOExtraArg extra;
    INIT_RASTERIO_EXTRA_ARG(extra);
    extra.eResampleAlg = GRIORA_Average;
    if (in->RasterIO(GF_Read, 0, src_y, map_w, src_rows, rgba.data(), w, rows, GDT_Byte, 4,
                     bands, 4, static_cast<GSpacing>(w) * 4, 1, &extra) != CE_None) {
      FailRaster(mosaic, "cannot read the map back");
    }
    IndexRow(order, rgba, &out, &histogram, &v.pixels);
    if (band->RasterIO(GF_Write, 0, y0, w, rows, out.data(), w, rows, GDT_Float32, 0, 0,
                       nullptr) != CE_None) {
      FailRaster(tmp, "cannot write the vegetation index");
    }
  }
  v.p2 = Percentile(histogram, v.pixels, 0.02);
  v.p50 = Percentile(histogram, v.pixels, 0.5);
  v.p98 = Percentile(histogram, v.pixels, 0.98);
  CPLStringList copt = CogOptions(compress, block_px, true);
  copt.SetNameValue("RESAMPLING", "AVERAGE");
  CopyToCog(std::move(ds), tmp, path, copt, "cannot write the vegetation index");
  v.time_s = SecondsSince(start);
  return v;
}

}  // namespace fleetmap::imaging
