// The ground surface fitted to the tie points: a block of nadir cameras over
// a hill, and over flat ground, with the tie points seen exactly as the
// cameras would see them (plus a fixed, small pixel noise).
#include "imaging/mosaic/bundle/ground_surface.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

constexpr double kPlaneZ = 200.0;

double Hill(double x, double y) {
  return kPlaneZ + 6.0 * std::exp(-((x - 40) * (x - 40) + (y - 40) * (y - 40)) / (2 * 25.0 * 25.0));
}

// 5 x 5 cameras 20 m apart, 50 m above the plane, looking straight down
// (OpenCV axes: x east, y south, z down), 1000 x 750 px with f = 1000 px;
// tie points every 2 m over the block, at the ground's height.
template <typename Ground>
BundleResult BlockOver(Ground ground) {
  BundleResult b;
  b.ground_z_m = kPlaneZ;
  Intrinsics in;
  in.f = 1000;
  in.cx = 500;
  in.cy = 375;
  in.width = 1000;
  in.height = 750;
  b.intrinsics.push_back(in);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 5; ++i) {
      CameraEstimate c;
      c.angle_axis = Eigen::Vector3d(M_PI, 0, 0);
      c.center = Eigen::Vector3d(i * 20.0, j * 20.0, kPlaneZ + 50.0);
      c.registered = true;
      b.cameras.push_back(c);
    }
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (double y = 0; y <= 80; y += 2) {
    for (double x = 0; x <= 80; x += 2) {
      TiePoint tp;
      tp.xy = Eigen::Vector2d(x, y);
      for (int c = 0; c < static_cast<int>(b.cameras.size()); ++c) {
        double u, v;
        if (!ProjectPoint(b, c, Eigen::Vector3d(x, y, ground(x, y)), &u, &v)) continue;
        if (u < 0 || v < 0 || u > in.width || v > in.height) continue;
        tp.seen.emplace_back(c, Eigen::Vector2d(u + noise(rng), v + noise(rng)));
      }
      if (tp.seen.size() >= 2) b.tie_points.push_back(tp);
    }
  }
  return b;
}

TEST(GroundSurface, AHillIsFoundFromTheTiePointsAndChosenOverThePlane) {
  const BundleResult b = BlockOver(Hill);
  const SurfaceFit f = FitGroundSurface(b, GroundChoice::kAuto);
  ASSERT_FALSE(f.surface.empty()) << f.reason;
  EXPECT_TRUE(f.used) << f.reason;
  EXPECT_GT(f.points, 1000);
  // On the plane the hill's points reproject metres off; on the surface,
  // to the noise.
  EXPECT_GT(f.plane_rms_px, 5.0) << f.reason;
  EXPECT_LT(f.surface_rms_px, 0.5) << f.reason;
  double worst = 0;
  for (double y = 10; y <= 70; y += 5) {
    for (double x = 10; x <= 70; x += 5) {
      worst = std::max(worst, std::fabs(f.surface.HeightAt(x, y) - Hill(x, y)));
    }
  }
  EXPECT_LT(worst, 0.2);
  EXPECT_NEAR(f.relief_m, 5.0, 1.0);
}

TEST(GroundSurface, FlatGroundKeepsThePlane) {
  const BundleResult b = BlockOver([](double, double) { return kPlaneZ; });
  const SurfaceFit f = FitGroundSurface(b, GroundChoice::kAuto);
  ASSERT_FALSE(f.surface.empty());
  EXPECT_FALSE(f.used) << f.reason;
  EXPECT_LT(f.relief_m, 0.2);
  // As set, whatever the tie points say.
  EXPECT_TRUE(FitGroundSurface(b, GroundChoice::kSurface).used);
  EXPECT_FALSE(FitGroundSurface(BlockOver(Hill), GroundChoice::kPlane).used);
}

TEST(GroundSurface, TooFewTiePointsKeepThePlaneAndSaySo) {
  BundleResult b = BlockOver(Hill);
  b.tie_points.resize(20);
  const SurfaceFit f = FitGroundSurface(b, GroundChoice::kAuto);
  EXPECT_TRUE(f.surface.empty());
  EXPECT_FALSE(f.used);
  EXPECT_NE(f.reason.find("only"), std::string::npos) << f.reason;
}

TEST(GroundSurface, IsWrittenAsAFloatCogInItsCrsWithEachNodeAPixelCentre) {
  const SurfaceFit f = FitGroundSurface(BlockOver(Hill), GroundChoice::kAuto);
  const std::filesystem::path dir = testing_util::FreshDir("ground_surface");
  WriteGroundSurface(f.surface, 32630, "ZSTD", dir / "dsm.tif");
  EXPECT_FALSE(std::filesystem::exists(dir / ".dsm.tif.grid.tif"));
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen((dir / "dsm.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterXSize(), f.surface.cols);
  EXPECT_EQ(ds->GetRasterBand(1)->GetRasterDataType(), GDT_Float32);
  EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32630");
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  double gt[6];
  ds->GetGeoTransform(gt);
  // The pixel under the hill's top holds the surface's height there.
  const int px = static_cast<int>((40.0 - gt[0]) / gt[1]);
  const int py = static_cast<int>((40.0 - gt[3]) / gt[5]);
  float z = 0;
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, px, py, 1, 1, &z, 1, 1, GDT_Float32, 0, 0,
                                           nullptr),
            CE_None);
  const double node_x = gt[0] + (px + 0.5) * gt[1], node_y = gt[3] + (py + 0.5) * gt[5];
  EXPECT_NEAR(z, f.surface.HeightAt(node_x, node_y), 1e-3);
  EXPECT_NEAR(z, Hill(node_x, node_y), 0.3);
  GDALClose(ds);
}

}  // namespace
}  // namespace fleetmap::imaging
