#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "imaging/capture/capture.h"
#include "imaging/capture/capture_files.h"
#include "imaging/exif_tags.h"
#include "imaging/capture/truth_raster.h"
#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

// A 60 x 40 m field in UTM 30N (near Belmonte) with a shed.
mission::Field SmallField() {
  mission::Field f;
  f.name = "test";
  const double x0 = 458800, y0 = 4448900;
  f.boundary = {{x0, y0}, {x0 + 60, y0}, {x0 + 60, y0 + 40}, {x0, y0 + 40}, {x0, y0}};
  mission::NoFlyZone shed;
  shed.name = "shed";
  shed.ring = {{x0 + 45, y0 + 28}, {x0 + 52, y0 + 28}, {x0 + 52, y0 + 34}, {x0 + 45, y0 + 34},
               {x0 + 45, y0 + 28}};
  f.no_fly.push_back(shed);
  return f;
}

// No photometric effects: what the lens sees.
CaptureOptions CleanOptions() {
  CaptureOptions o;
  o.distortion_k1 = o.distortion_k2 = 0.0;
  o.vignetting = o.exposure_sigma = o.white_balance_sigma = 0.0;
  o.noise_sigma_dn = o.shot_noise = 0.0;
  o.markers = 4;
  return o;
}

mission::Camera SmallCamera() {
  mission::Camera c;
  c.width_px = 320;
  c.height_px = 240;
  return c;
}

Shot NadirShot(const mission::Utm& at, double height_m, double yaw_rad) {
  Shot s;
  s.vehicle = "t1";
  s.camera = SmallCamera();
  s.true_utm = s.measured_utm = at;
  s.true_height_m = s.measured_height_m = height_m;
  s.true_rpy = s.measured_rpy = Eigen::Vector3d(0, 0, yaw_rad);
  return s;
}

double RmsDifference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  d.convertTo(d, CV_32F);
  return std::sqrt(cv::mean(d.mul(d))[0]);
}

TEST(CameraModel, ProjectInvertsTheDistortedRays) {
  const CameraModel model(mission::Camera{}, -0.05, 0.01);
  for (auto [u, v] : {std::pair{0, 0}, {639, 480}, {1279, 959}, {100, 900}}) {
    const cv::Vec2f r = model.Rays().at<cv::Vec2f>(v, u);
    cv::Point2d px;
    ASSERT_TRUE(model.Project(Eigen::Vector3d(r[0], r[1], 1.0), &px));
    EXPECT_NEAR(px.x, u + 0.5, 1e-3);
    EXPECT_NEAR(px.y, v + 0.5, 1e-3);
  }
}

TEST(CameraModel, NadirCameraLooksDownWithTheImageTopForward) {
  // Yaw 90 degrees in ENU: the vehicle faces north.
  const CameraPose p = NadirCameraPose(Eigen::Vector3d(0, 0, 20), Eigen::Vector3d(0, 0, M_PI / 2));
  const Eigen::Vector3d axis = p.world_from_camera * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up = p.world_from_camera * -Eigen::Vector3d::UnitY();
  EXPECT_NEAR(axis.z(), -1.0, 1e-12);
  EXPECT_NEAR(up.y(), 1.0, 1e-12);  // north
  const Eigen::Vector3d hpr = AircraftAnglesDeg(Eigen::Vector3d(0.1, -0.05, M_PI / 2));
  EXPECT_NEAR(hpr.x(), 0.0, 1e-9);                    // heading north
  EXPECT_NEAR(hpr.y(), 0.05 * 180 / M_PI, 1e-9);      // nose up
  EXPECT_NEAR(hpr.z(), 0.1 * 180 / M_PI, 1e-9);       // right wing down
  const Eigen::Vector3d back = RpyFromAircraftDeg(hpr);
  EXPECT_NEAR(back.x(), 0.1, 1e-12);
  EXPECT_NEAR(back.y(), -0.05, 1e-12);
  EXPECT_NEAR(std::remainder(back.z() - M_PI / 2, 2 * M_PI), 0.0, 1e-12);
}

TEST(GroundTruth, MarkersAreWhereTheyAreSaidToBe) {
  const mission::Field field = SmallField();
  const GroundTruth truth(field, CleanOptions(), 3, 20.0);
  ASSERT_GE(truth.markers().size(), 2u);
  const CameraModel model(SmallCamera(), 0.0, 0.0);
  for (const Marker& m : truth.markers()) {
    // Photograph the marker from 12 m, offset so it is off-centre, tilted.
    Shot s = NadirShot(m.utm + mission::Utm(1.3, -0.8), 12.0, 0.4);
    s.true_rpy.x() = 0.05;
    s.true_rpy.y() = -0.04;
    const cv::Mat image = RenderShot(truth, model, s, CleanOptions(), 1);
    const CameraPose pose = NadirCameraPose(
        Eigen::Vector3d(s.true_utm.x(), s.true_utm.y(), s.true_height_m), s.true_rpy);
    cv::Point2d expected;
    ASSERT_TRUE(model.Project(pose.world_from_camera.transpose() *
                                  (Eigen::Vector3d(m.utm.x(), m.utm.y(), 0) - pose.position),
                              &expected));
    // The checkerboard's saddle point, found from 2 px away.
    cv::Mat gray;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corner{cv::Point2f(expected.x + 2 - 0.5, expected.y - 2 - 0.5)};
    cv::cornerSubPix(gray, corner, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 1e-3));
    // cornerSubPix works in pixel-centre coordinates; Project in corner ones.
    EXPECT_NEAR(corner[0].x + 0.5, expected.x, 0.3) << m.name;
    EXPECT_NEAR(corner[0].y + 0.5, expected.y, 0.3) << m.name;
  }
}

TEST(GroundTruth, TheTruthRasterIsWhatThePhotosSee) {
  const auto dir = testing_util::FreshDir("truth");
  const mission::Field field = SmallField();
  const CaptureOptions o = CleanOptions();
  const GroundTruth truth(field, o, 5, 20.0);
  mission::Box extent = field.Bounds();
  WriteTruthGeoTiff(truth, extent, 0.01, 32630, dir / "truth.tif");
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open((dir / "truth.tif").c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->GetRasterXSize(), 6000);
  EXPECT_EQ(ds->GetRasterYSize(), 4000);
  EXPECT_EQ(ds->GetRasterCount(), 3);
  double gt[6];
  ds->GetGeoTransform(gt);
  EXPECT_DOUBLE_EQ(gt[0], 458800.0);
  EXPECT_DOUBLE_EQ(gt[3], 4448940.0);
  EXPECT_DOUBLE_EQ(gt[1], 0.01);
  EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32630");

  // A north-up nadir photo (320 px wide) from 4 m over the field's centre,
  // GSD 1.7 cm, against the raster resampled to the photo's pixels.
  const mission::Utm centre(458830.0, 4448920.0);
  const Shot s = NadirShot(centre, 4.0, M_PI / 2);
  const CameraModel model(s.camera, 0.0, 0.0);
  const cv::Mat photo = RenderShot(truth, model, s, o, 1);
  const double gsd = 4.0 / model.fx();
  const int win = 800;  // 8 m of raster around the centre
  const int x0 = static_cast<int>((centre.x() - gt[0]) / 0.01) - win / 2;
  const int y0 = static_cast<int>((gt[3] - centre.y()) / 0.01) - win / 2;
  cv::Mat raster(win, win, CV_8UC3);
  int bands[3] = {3, 2, 1};
  ASSERT_EQ(ds->RasterIO(GF_Read, x0, y0, win, win, raster.data, win, win, GDT_Byte, 3, bands, 3,
                         win * 3, 1, nullptr),
            CE_None);
  cv::Mat mapx(photo.rows, photo.cols, CV_32F), mapy(photo.rows, photo.cols, CV_32F);
  for (int v = 0; v < photo.rows; ++v) {
    for (int u = 0; u < photo.cols; ++u) {
      const double e = centre.x() + (u + 0.5 - model.cx()) * gsd;   // east
      const double n = centre.y() - (v + 0.5 - model.cy()) * gsd;   // north
      mapx.at<float>(v, u) = static_cast<float>((e - gt[0]) / 0.01 - 0.5 - x0);
      mapy.at<float>(v, u) = static_cast<float>((gt[3] - n) / 0.01 - 0.5 - y0);
    }
  }
  cv::Mat expected;
  cv::remap(raster, expected, mapx, mapy, cv::INTER_LINEAR);
  // Both low-passed: the photo samples mip-mapped textures, the reference
  // resamples the full-resolution raster; the content must agree.
  cv::Mat photo_lp, expected_lp;
  cv::GaussianBlur(photo, photo_lp, cv::Size(), 1.5);
  cv::GaussianBlur(expected, expected_lp, cv::Size(), 1.5);
  const double rms = RmsDifference(photo_lp, expected_lp);
  EXPECT_LT(rms, 0.03 * 255) << "RMS " << rms << " DN";  // JPEG in the raster, resampling
  const cv::Scalar a = cv::mean(photo), b = cv::mean(expected);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 0.01 * 255);
}

TEST(Capture, RenderMatchesTheReferenceRender) {
  // The reference was rendered by this code at a known pose with every
  // camera effect on; FLEETMAP_REGENERATE_GOLDEN=1 rewrites it.
  const mission::Field field = SmallField();
  CaptureOptions o;
  o.markers = 4;
  const GroundTruth truth(field, o, 11, 20.0);
  Shot s = NadirShot(mission::Utm(458825.0, 4448918.0), 15.0, 0.3);
  s.true_rpy.x() = 0.04;
  s.true_velocity = Eigen::Vector3d(2.0, 0.5, 0.0);
  s.index = 7;
  const cv::Mat image = RenderShot(truth, CameraModel(s.camera, o.distortion_k1, o.distortion_k2),
                                   s, o, 11);
  const std::string golden = testing_util::SourcePath("tests/imaging/data/reference_render.png");
  if (std::getenv("FLEETMAP_REGENERATE_GOLDEN")) cv::imwrite(golden, image);
  const cv::Mat reference = cv::imread(golden, cv::IMREAD_COLOR);
  ASSERT_FALSE(reference.empty()) << golden;
  ASSERT_EQ(reference.size(), image.size());
  EXPECT_LT(RmsDifference(image, reference), 0.01 * 255);
  // And the effects are there: a render without them differs.
  const cv::Mat clean = RenderShot(truth, CameraModel(s.camera, 0, 0), s, CleanOptions(), 11);
  EXPECT_GT(RmsDifference(clean, reference), 2.0);
}

TEST(Capture, RenderingIsDeterministicAndSeeded) {
  const mission::Field field = SmallField();
  CaptureOptions o;
  const GroundTruth truth(field, o, 2, 20.0);
  const Shot s = NadirShot(mission::Utm(458830.0, 4448920.0), 20.0, 1.0);
  const CameraModel model(s.camera, o.distortion_k1, o.distortion_k2);
  const cv::Mat a = RenderShot(truth, model, s, o, 5), b = RenderShot(truth, model, s, o, 5);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  const cv::Mat c = RenderShot(truth, model, s, o, 6);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
}

TEST(Capture, ExifGpsReadsBackThroughExiv2AndGdal) {
  const auto dir = testing_util::FreshDir("exif");
  const mission::Field field = SmallField();
  CaptureOptions o;
  o.markers = 4;
  const GroundTruth truth(field, o, 2, 20.0);
  const mission::GeoFrame frame = mission::GeoFrame::ForZone(30, true);
  std::vector<Shot> shots;
  for (int i = 0; i < 3; ++i) {
    Shot s = NadirShot(mission::Utm(458810.0 + 15 * i, 4448920.0), 20.0 + i, 0.2 * i);
    s.index = i;
    s.measured_utm = s.true_utm + mission::Utm(1.2, -0.7);
    s.measured_height_m = s.true_height_m + 0.4;
    s.camera.make = "AcmeCam";
    s.camera.model = "X1";
    shots.push_back(s);
  }
  const CaptureReport r = WritePhotos(truth, shots, o, frame, 612.0, 1, dir);
  EXPECT_EQ(r.photos, 3);
  GDALAllRegister();
  for (const Shot& s : shots) {
    const auto path = dir / PhotoName(s);
    const mission::LatLon ll = frame.ToLatLon(s.measured_utm);
    std::string why;
    const auto tags = ReadPhotoTags(path, &why);
    ASSERT_TRUE(tags) << why;
    EXPECT_TRUE(tags->has_gps);
    EXPECT_NEAR(tags->lat_deg, ll.lat_deg, 1e-8);
    EXPECT_NEAR(tags->lon_deg, ll.lon_deg, 1e-8);
    EXPECT_NEAR(tags->alt_m, 612.0 + s.measured_height_m, 1e-3);
    EXPECT_EQ(tags->make, "AcmeCam");
    EXPECT_EQ(tags->model, "X1");
    EXPECT_NEAR(tags->focal_length_mm, 4.5, 1e-9);
    EXPECT_NEAR(tags->sensor_width_mm, 6.17, 1e-3);
    EXPECT_EQ(tags->width_px, 320);
    // GDAL's JPEG driver: "(40) (11) (24.68...)" degrees, minutes, seconds.
    std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER));
    ASSERT_TRUE(ds);
    const char* lat = ds->GetMetadataItem("EXIF_GPSLatitude");
    const char* lon_ref = ds->GetMetadataItem("EXIF_GPSLongitudeRef");
    ASSERT_TRUE(lat && lon_ref);
    double d, m, sec;
    ASSERT_EQ(std::sscanf(lat, "(%lf) (%lf) (%lf)", &d, &m, &sec), 3) << lat;
    EXPECT_NEAR(d + m / 60 + sec / 3600, ll.lat_deg, 1e-7);
    EXPECT_STREQ(lon_ref, "W");
    EXPECT_EQ(ds->GetRasterXSize(), 320);
  }
  // The truth's sidecar: one row per photo with measured and true columns.
  std::istringstream csv(CamerasCsv(shots, frame, 612.0));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_NE(header.find("true_easting_m"), std::string::npos);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3);
  int observations = -1;
  std::istringstream gcp(GcpList(truth, shots, o, frame, 612.0, &observations));
  std::getline(gcp, line);
  EXPECT_EQ(line, "EPSG:32630");
  EXPECT_GE(observations, 0);
  // OpenDroneMap's geo.txt: the measured position and height, longitude first.
  std::istringstream geo(GeoTxt(shots, frame, 612.0, 1.5, 3.0));
  std::getline(geo, line);
  EXPECT_EQ(line, "EPSG:4326");
  for (const Shot& s : shots) {
    ASSERT_TRUE(std::getline(geo, line));
    std::istringstream f(line);
    std::string image;
    double lon = 0, lat = 0, alt = 0, yaw = 0, pitch = 0, roll = 0, h = 0, v = 0;
    ASSERT_TRUE(f >> image >> lon >> lat >> alt >> yaw >> pitch >> roll >> h >> v) << line;
    const mission::LatLon ll = frame.ToLatLon(s.measured_utm);
    EXPECT_EQ(image, PhotoName(s));
    EXPECT_NEAR(lon, ll.lon_deg, 1e-8);
    EXPECT_NEAR(lat, ll.lat_deg, 1e-8);
    EXPECT_NEAR(alt, 612.0 + s.measured_height_m, 1e-3);
    EXPECT_NEAR(h, 1.5, 1e-9);
    EXPECT_NEAR(v, 3.0, 1e-9);
  }
}

TEST(Capture, ANonImageIsReportedNotCrashedOn) {
  const auto dir = testing_util::FreshDir("corrupt");
  testing_util::WriteFile(dir / "broken.jpg", "\xff\xd8\xff not really a jpeg");
  testing_util::WriteFile(dir / "text.jpg", "just text");
  std::string why;
  const auto broken = ReadPhotoTags(dir / "broken.jpg", &why);
  EXPECT_TRUE(!broken || !broken->has_gps);
  EXPECT_FALSE(ReadPhotoTags(dir / "text.jpg", &why));
  EXPECT_NE(why.find("text.jpg"), std::string::npos) << why;
  EXPECT_FALSE(ReadPhotoTags(dir / "missing.jpg", &why));
}

}  // namespace
}  // namespace fleetmap::imaging
