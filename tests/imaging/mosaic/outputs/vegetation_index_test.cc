#include "imaging/mosaic/outputs/vegetation_index.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <memory>

#include "core/error.h"
#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

namespace fs = std::filesystem;

// A 4 x 2 RGBA map: pixels of known colour, one without data.
fs::path TinyMap(const fs::path& dir) {
  GDALAllRegister();
  const fs::path path = dir / "mosaic.tif";
  std::unique_ptr<GDALDataset> ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      path.c_str(), 4, 2, 4, GDT_Byte, nullptr));
  double gt[6] = {500000, 0.1, 0, 4500000, 0, -0.1};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32617);
  ds->SetSpatialRef(&srs);
  // (band 1, band 2, band 3, alpha) per pixel, row by row.
  const unsigned char px[8][4] = {{200, 100, 50, 255}, {50, 100, 200, 255}, {100, 100, 100, 255},
                                  {0, 0, 0, 0},        {180, 60, 20, 255},  {30, 150, 40, 255},
                                  {0, 0, 0, 255},      {90, 120, 30, 255}};
  for (int b = 0; b < 4; ++b) {
    unsigned char plane[8];
    for (int k = 0; k < 8; ++k) plane[k] = px[k][b];
    EXPECT_EQ(ds->GetRasterBand(b + 1)->RasterIO(GF_Write, 0, 0, 4, 2, plane, 4, 2, GDT_Byte, 0, 0,
                                                 nullptr),
              CE_None);
  }
  return path;
}

std::vector<float> Read(const fs::path& path) {
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
  EXPECT_NE(ds, nullptr);
  std::vector<float> v(8);
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, 4, 2, v.data(), 4, 2, GDT_Float32, 0, 0,
                                           nullptr),
            CE_None);
  return v;
}

TEST(VegetationIndex, NdviFromTheNearInfraredInTheFirstBandAndBlueInTheThird) {
  const fs::path dir = testing_util::FreshDir("ndvi");
  const VegetationIndex v = WriteVegetationIndex(TinyMap(dir), BandOrder::kNgb, 0.0, "DEFLATE", 128,
                                                 dir / "vegetation.tif");
  EXPECT_EQ(v.index, "NDVI");
  const std::vector<float> got = Read(dir / "vegetation.tif");
  EXPECT_NEAR(got[0], (200.0 - 50) / 250, 1e-6);
  EXPECT_NEAR(got[1], (50.0 - 200) / 250, 1e-6);
  EXPECT_NEAR(got[2], 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(got[3]));  // no data
  EXPECT_NEAR(got[4], (180.0 - 20) / 200, 1e-6);
  EXPECT_TRUE(std::isnan(got[6]));  // black: undefined
  EXPECT_EQ(v.pixels, 6);
  EXPECT_FALSE(fs::exists(dir / ".vegetation.tif.rows.tif"));
}

TEST(VegetationIndex, VariFromTheVisibleBandsOfAnRgbCamera) {
  const fs::path dir = testing_util::FreshDir("vari");
  const VegetationIndex v = WriteVegetationIndex(TinyMap(dir), BandOrder::kRgb, 0.0, "ZSTD", 128,
                                                 dir / "vegetation.tif");
  EXPECT_EQ(v.index, "VARI");
  const std::vector<float> got = Read(dir / "vegetation.tif");
  EXPECT_NEAR(got[5], (150.0 - 30) / (150 + 30 - 40), 1e-6);  // green: positive
  EXPECT_NEAR(got[0], std::max(-1.0, (100.0 - 200) / (100 + 200 - 50)), 1e-6);
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen((dir / "vegetation.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterBand(1)->GetRasterDataType(), GDT_Float32);
  EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32617");
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  GDALClose(ds);
}

TEST(VegetationIndex, AMapThatCannotBeReadIsAClearError) {
  const fs::path dir = testing_util::FreshDir("vegetation_bad");
  testing_util::WriteFile(dir / "mosaic.tif", "not a tiff");
  try {
    WriteVegetationIndex(dir / "mosaic.tif", BandOrder::kRgb, 0.0, "DEFLATE", 64, dir / "v.tif");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mosaic.tif: cannot read the map back"), std::string::npos)
        << e.what();
  }
}

// At twice the map's GSD: the bands of each 2 x 2 averaged, then the
// index; a pixel half without data is still one, divided by its alpha.
TEST(VegetationIndex, ACoarserIndexAveragesTheBandsFirst) {
  const fs::path dir = testing_util::FreshDir("ndvi_coarse");
  const VegetationIndex v = WriteVegetationIndex(TinyMap(dir), BandOrder::kNgb, 0.2, "DEFLATE", 128,
                                                 dir / "vegetation.tif");
  EXPECT_NEAR(v.gsd_m, 0.2, 1e-12);
  std::unique_ptr<GDALDataset> ds(
      static_cast<GDALDataset*>(GDALOpen((dir / "vegetation.tif").c_str(), GA_ReadOnly)));
  ASSERT_NE(ds, nullptr);
  ASSERT_EQ(ds->GetRasterXSize(), 2);
  ASSERT_EQ(ds->GetRasterYSize(), 1);
  float got[2];
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, 2, 1, got, 2, 1, GDT_Float32, 0, 0,
                                           nullptr),
            CE_None);
  // Left 2 x 2: band 1 (200 + 50 + 180 + 30) / 4 = 115, band 3 (50 + 200 +
  // 20 + 40) / 4 = 77.5, each rounded to a byte by the averaging read.
  EXPECT_NEAR(got[0], (115.0 - 78) / (115 + 78), 0.01);
  double g2[6];
  ds->GetGeoTransform(g2);
  EXPECT_NEAR(g2[1], 0.2, 1e-12);
}

}  // namespace
}  // namespace fleetmap::imaging
