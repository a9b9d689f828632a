// The photo checks of `fleetmap check` on photos made here (issue 37).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "imaging/check/photo_footprint.h"
#include "imaging/check/photo_quality.h"
#include "imaging/check/strip_overlap.h"

namespace fleetmap::imaging {
namespace {

// A 1280 x 960 photo of the default camera (4.5 mm on a 6.17 x 4.55 mm
// sensor) at (x, y), looking down.
Photo At(double x, double y, const std::string& name, const std::string& time = "") {
  Photo p;
  p.name = name;
  p.width_px = 1280;
  p.height_px = 960;
  p.focal_px = 4.5 / 6.17 * 1280;
  p.aspect = (4.5 / 4.55 * 960) / p.focal_px;
  p.camera_key = "default";
  p.gps = Eigen::Vector3d(x, y, 40.0);
  p.capture_time = time;
  return p;
}

TEST(Footprint, ANadirPhotoSeesTheCamerasFootprintTurnedByItsHeading) {
  const Photo p = At(100, 200, "a.jpg");
  const auto north = FootprintOf(p, 0.0, 40.0);
  ASSERT_TRUE(north);
  // Top left is north-west: image x east, image top north.
  EXPECT_NEAR(north->corners[0].x(), 100 - 40 * 6.17 / 4.5 / 2, 1e-6);
  EXPECT_NEAR(north->corners[0].y(), 200 + 40 * 4.55 / 4.5 / 2, 1e-6);
  EXPECT_NEAR(north->gsd_m, 40 * 6.17 / 4.5 / 1280, 1e-9);
  EXPECT_NEAR(north->tilt_deg, 0.0, 1e-9);
  const auto east = FootprintOf(p, 90.0, 40.0);
  ASSERT_TRUE(east);
  // Image top east: the top-left corner is north-east.
  EXPECT_NEAR(east->corners[0].x(), 100 + 40 * 4.55 / 4.5 / 2, 1e-6);
  EXPECT_NEAR(east->corners[0].y(), 200 + 40 * 6.17 / 4.5 / 2, 1e-6);
}

TEST(Footprint, AGimbalTiltedTowardsTheHorizonSeesNoGround) {
  Photo p = At(0, 0, "a.jpg");
  p.has_attitude = true;
  p.pitch_deg = -10.0;  // 80 degrees from straight down: the top rays see the sky
  EXPECT_FALSE(FootprintOf(p, 0.0, 40.0));
  p.pitch_deg = -80.0;
  const auto f = FootprintOf(p, 0.0, 40.0);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->tilt_deg, 10.0, 1e-6);
}

// Field-like texture: smoothed noise, the same statistics in every photo.
cv::Mat Texture(int seed) {
  cv::Mat m(960, 1280, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::NORMAL, cv::Scalar(110, 120, 90), cv::Scalar(30, 30, 30));
  cv::GaussianBlur(m, m, cv::Size(), 1.2);
  return m;
}

TEST(PhotoQuality, FlagsTheBlurredTheDarkAndTheRepeatedPhotoAlone) {
  PhotoSet set;
  std::vector<PhotoLook> looks;
  std::vector<std::optional<GroundFootprint>> fp;
  for (int i = 0; i < 12; ++i) {
    char time[32];
    std::snprintf(time, sizeof time, "2026:06:01 10:00:%02d", i);
    set.photos.push_back(At(0, 10.0 * i, "p" + std::to_string(i) + ".jpg", time));
    cv::Mat img = Texture(i);
    if (i == 4) cv::GaussianBlur(img, img, cv::Size(), 3.0);
    if (i == 7) img.convertTo(img, -1, 0.35);
    looks.push_back(MeasureLook(img));
  }
  set.photos.push_back(At(0.3, 110.0, "p11_again.jpg", "2026:06:01 10:00:11"));
  looks.push_back(MeasureLook(Texture(11)));
  for (const Photo& p : set.photos) fp.push_back(FootprintOf(p, 0.0, 40.0));
  const std::vector<PhotoQuality> q = JudgeQuality(set, looks, fp, QualityLimits());
  for (size_t i = 0; i < q.size(); ++i) {
    const std::string kinds = q[i].flags.empty() ? "" : q[i].flags.front().kind;
    const std::string want = i == 4 ? "blurred" : i == 7 ? "dark" : i == 12 ? "duplicate" : "";
    EXPECT_EQ(kinds, want) << set.photos[i].name << " sharpness " << q[i].sharpness_ratio
                           << " level " << q[i].level_ratio;
    EXPECT_LE(q[i].flags.size(), 1u) << set.photos[i].name;
  }
  EXPECT_EQ(q[12].duplicate_of, 11);
}

TEST(PhotoQuality, MotionBlurIsSpeedTimesExposureOverTheGsd) {
  PhotoSet set;
  set.photos.push_back(At(0, 0, "fast.jpg"));
  set.photos[0].has_speed = true;
  set.photos[0].speed_mps = 30.0;  // 2.2 px at 4.3 cm
  set.photos[0].exposure_time_s = 1.0 / 320;
  const std::vector<std::optional<GroundFootprint>> fp = {FootprintOf(set.photos[0], 0.0, 40.0)};
  const std::vector<PhotoQuality> q = JudgeQuality(set, {MeasureLook(Texture(1))}, fp, QualityLimits());
  EXPECT_NEAR(q[0].motion_blur_px, 30.0 / 320 / fp[0]->gsd_m, 1e-9);
  ASSERT_EQ(q[0].flags.size(), 1u);
  EXPECT_EQ(q[0].flags[0].kind, "motion_blur");
}

TEST(Strips, TwoVehiclesFlyingAtOnceKeepTheirOwnStrips) {
  // Two serpentines of 3 strips of 6 photos, 500 m apart, their photos
  // interleaved in time.
  PhotoSet set;
  int t = 0;
  for (int k = 0; k < 18; ++k) {
    const int strip = k / 6, along = strip % 2 ? 5 - k % 6 : k % 6;
    for (double x0 : {0.0, 500.0}) {
      char time[32];
      std::snprintf(time, sizeof time, "2026:06:01 10:%02d:%02d", t / 60, t % 60);
      ++t;
      set.photos.push_back(At(x0 + 30.0 * strip, 16.0 * along, "x" + std::to_string(t), time));
    }
  }
  std::vector<std::optional<GroundFootprint>> fp;
  for (const Photo& p : set.photos) fp.push_back(FootprintOf(p, 0.0, 40.0));
  const std::vector<Strip> strips = FindStrips(set, fp);
  ASSERT_EQ(strips.size(), 6u);
  for (const Strip& s : strips) {
    EXPECT_EQ(s.photos.size(), 6u);
    // 16 m steps of a 40.4 m long footprint; strips 30 m apart, 54.8 m wide.
    EXPECT_NEAR(s.front_overlap_median, 1 - 16.0 / (40 * 4.55 / 4.5), 1e-6);
    EXPECT_NEAR(s.side_overlap_median, 1 - 30.0 / (40 * 6.17 / 4.5), 1e-6);
  }
}

}  // namespace
}  // namespace fleetmap::imaging
