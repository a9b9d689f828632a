#pragma once
// A tiny photo as fleetmap captures it: the seed of fuzz/fuzz_photo.cc and
// the input of the ReadPhoto tests.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "imaging/exif_tags.h"

namespace fleetmap::testing_util {

/// 64 x 48 px of random colours (a fixed seed), so that it has features.
inline cv::Mat SmallImage() {
  cv::Mat img(48, 64, CV_8UC3);
  cv::RNG rng(2011);
  rng.fill(img, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(255));
  return img;
}

/// SmallImage() as a JPEG.
inline std::vector<unsigned char> SmallJpeg() {
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", SmallImage(), jpeg, {cv::IMWRITE_JPEG_QUALITY, 80});
  return jpeg;
}

/// The EXIF tags fleetmap writes for SmallImage() taken over Belmonte: the
/// default camera's focal length and sensor, GPS position and heading.
inline imaging::PhotoTags SmallPhotoTags() {
  imaging::PhotoTags t;
  t.make = "fleetmap";
  t.model = "small";
  t.focal_length_mm = 4.5;
  t.sensor_width_mm = 6.17;
  t.sensor_height_mm = 4.55;
  t.width_px = 64;
  t.height_px = 48;
  t.has_gps = true;
  t.has_altitude = true;
  t.lat_deg = 40.19;
  t.lon_deg = -3.48;
  t.alt_m = 720;
  t.has_heading = true;
  t.heading_deg = 90;
  return t;
}

}  // namespace fleetmap::testing_util
