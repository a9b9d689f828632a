#include <gtest/gtest.h>

#include <exiv2/exiv2.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "imaging/exif_tags.h"
#include "imaging/mosaic/geo_file.h"
#include "imaging/mosaic/map_size.h"
#include "imaging/photo_intrinsics.h"
#include "imaging/mosaic/photo_set.h"
#include "tests/support/small_photo.h"
#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

namespace fs = std::filesystem;

// testing_util::SmallJpeg() with its EXIF tags, changed by `edit`.
fs::path TaggedPhoto(const fs::path& dir, const std::string& name,
                     void (*edit)(PhotoTags*) = nullptr) {
  PhotoTags t = testing_util::SmallPhotoTags();
  if (edit) edit(&t);
  const std::vector<unsigned char> bytes = WithExif(testing_util::SmallJpeg(), t);
  return testing_util::WriteFile(dir / name, std::string(bytes.begin(), bytes.end()));
}

TEST(ReadPhoto, AGoodPhotoGivesItsGeotagAndFocalLength) {
  const fs::path dir = testing_util::FreshDir("good");
  std::string why;
  Geotag tag;
  const auto p = ReadPhoto(TaggedPhoto(dir, "a.jpg"), std::nullopt, std::nullopt, 0.0, &tag, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_NEAR(tag.lat_deg, 40.19, 1e-7);
  EXPECT_NEAR(tag.lon_deg, -3.48, 1e-7);
  EXPECT_NEAR(p->focal_px, 4.5 / 6.17 * 64, 0.05);
}

// fleetmap's camera (4.5 mm on a 6.17 mm sensor) is 26.3 mm in 35 mm
// terms: the tag says 26 (it said 25, which put tools that read it, as
// OpenDroneMap does, 5 % off). Each EXIF route to the focal length, read
// back from the file, agrees with the camera within 1 %.
TEST(ReadPhoto, TheFocalLengthReadByEachOfTheThreeExifRoutesAgreesWithinOnePercent) {
  mission::Camera camera;
  camera.focal_length_mm = 4.5;
  camera.sensor_width_mm = 6.17;
  camera.sensor_height_mm = 4.55;
  camera.width_px = 4000;  // the camera's; the file holds 64 x 48 (resized)
  camera.height_px = 3000;
  const fs::path dir = testing_util::FreshDir("focal_routes");
  const std::vector<unsigned char> bytes = WithExif(testing_util::SmallJpeg(), CameraTags(camera));
  const fs::path path = testing_util::WriteFile(dir / "a.jpg", std::string(bytes.begin(), bytes.end()));
  std::string why;
  const std::optional<PhotoTags> read = ReadPhotoTags(path, &why);
  ASSERT_TRUE(read) << why;
  EXPECT_EQ(read->focal_length_35mm, 26.0);
  const double truth_px = 4.5 / 6.17 * 64;
  PhotoTags focal_plane = *read, only_35mm = *read, table = *read;
  only_35mm.focal_length_mm = only_35mm.sensor_width_mm = only_35mm.sensor_height_mm = 0;
  table.sensor_width_mm = table.sensor_height_mm = table.focal_length_35mm = 0;
  table.make = "DJI";  // a camera of the built-in table with this sensor
  table.model = "FC220";
  for (const auto& [route, tags] : {std::pair{"focal-plane resolution", focal_plane},
                                    std::pair{"35 mm equivalent", only_35mm},
                                    std::pair{"camera table", table}}) {
    const auto e = EstimateFocal(tags, 64, 48, 0.0, std::nullopt, &why);
    ASSERT_TRUE(e) << route << ": " << why;
    EXPECT_EQ(e->source, route);
    EXPECT_NEAR(e->focal_px / truth_px, 1.0, 0.01) << route;
  }
}

// Found by fuzz/fuzz_photo.cc: a GPS tag with no value made exiv2 throw
// std::out_of_range, which ended the whole mosaic.
TEST(ReadPhoto, AnExifTagWithoutAValueIsAReasonNotACrash) {
  std::string why;
  const auto p = ReadPhoto(testing_util::SourcePath("tests/imaging/data/fuzz_photo_empty_exif_tag.jpg"),
                           std::nullopt, std::nullopt, 0.0, nullptr, &why);
  EXPECT_FALSE(p);
  EXPECT_FALSE(why.empty());
}

// Found by fuzz/fuzz_photo.cc in CI: a .jpg whose bytes OpenCV took for
// DICOM; its GDCM decoder asserted and aborted the whole process.
TEST(ReadPhoto, AFileThatIsNotAJpegPngOrTiffNeverReachesTheDecoders) {
  std::string why;
  const auto p = ReadPhoto(testing_util::SourcePath("tests/imaging/data/fuzz_photo_dicom_in_jpeg.jpg"),
                           std::nullopt, std::nullopt, 0.0, nullptr, &why);
  EXPECT_FALSE(p);
  EXPECT_EQ(why, "not a JPEG, PNG or TIFF file (by its first bytes)");
}

// OpenCV shrinks a PNG or TIFF for a reduced decode with cv::resize, which
// throws for an image smaller than the reduction (found by fuzz_photo).
TEST(ReadPhoto, AnImageSmallerThanTheReducedDecodeIsAReasonNotACrash) {
  const fs::path dir = testing_util::FreshDir("tiny");
  const fs::path path = dir / "tiny.png";
  ASSERT_TRUE(cv::imwrite(path.string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar(90, 120, 60))));
  std::string why;
  const auto p = ReadPhoto(path, std::nullopt, std::nullopt, 0.0, nullptr, &why);
  EXPECT_FALSE(p);
  EXPECT_EQ(why, "the image data cannot be decoded");
}

// A PNG without EXIF is a photo when geo.txt and the configured camera
// give what EXIF would (its signature was once compared as signed chars,
// so no PNG ever passed).
// Issue 14: a PNG renamed .jpg was "the JPEG is truncated"; the bytes say
// what it is.
TEST(ReadPhoto, APngNamedJpgIsReadAsThePngItIs) {
  const fs::path dir = testing_util::FreshDir("png_as_jpg");
  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), testing_util::SmallImage()));
  fs::rename(dir / "a.png", dir / "a.jpg");
  mission::Camera camera;
  camera.width_px = testing_util::SmallImage().cols;
  camera.height_px = testing_util::SmallImage().rows;
  std::string why;
  Geotag tag;
  const auto p = ReadPhoto(dir / "a.jpg", Geotag{40.19, -3.48, 700.0, false, 0.0, true, ""}, camera, 0.0, &tag,
                           &why);
  ASSERT_TRUE(p) << why;
  EXPECT_EQ(p->width_px, camera.width_px);
}

// OpenDroneMap's geo.txt, in degrees or in UTM: each line's position,
// altitude and yaw; a bad line is a warning with its number, and a CRS
// fleetmap does not read leaves the geotags to EXIF, with a warning.
TEST(ReadGeoFile, ReadsDegreesAndUtmAndNamesWhatItLeavesOut) {
  const fs::path dir = testing_util::FreshDir("geo_file");
  std::vector<std::string> warnings;
  const auto degrees = ReadGeoFile(testing_util::WriteFile(dir / "geo.txt",
      "EPSG:4326\n"
      "a.jpg -3.48 40.19 712.5 90 1 2 1.5 3\n"
      "# a comment\n"
      "b.jpg -3.49 40.18\n"
      "c.jpg nowhere\n"), &warnings);
  ASSERT_EQ(degrees.size(), 2u);
  EXPECT_NEAR(degrees.at("a.jpg").lat_deg, 40.19, 1e-12);
  EXPECT_NEAR(degrees.at("a.jpg").lon_deg, -3.48, 1e-12);
  EXPECT_NEAR(degrees.at("a.jpg").alt_m, 712.5, 1e-12);
  EXPECT_TRUE(degrees.at("a.jpg").has_heading);
  EXPECT_NEAR(degrees.at("a.jpg").heading_deg, 90.0, 1e-12);
  EXPECT_FALSE(degrees.at("b.jpg").has_altitude);
  EXPECT_FALSE(degrees.at("b.jpg").has_heading);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "geo.txt:5: not 'image x y [z [yaw pitch roll]]'; line ignored");

  const mission::GeoFrame utm = mission::GeoFrame::ForZone(30, true);
  const mission::Utm p = utm.ToUtm({40.19, -3.48});
  warnings.clear();
  const auto in_utm = ReadGeoFile(testing_util::WriteFile(dir / "utm.txt",
      "WGS84 UTM 30N\nd.jpg " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " 700\n"),
      &warnings);
  ASSERT_EQ(in_utm.size(), 1u);
  EXPECT_NEAR(in_utm.at("d.jpg").lat_deg, 40.19, 1e-7);
  EXPECT_NEAR(in_utm.at("d.jpg").lon_deg, -3.48, 1e-7);
  EXPECT_TRUE(warnings.empty());

  const auto other = ReadGeoFile(testing_util::WriteFile(dir / "lambert.txt",
      "EPSG:2154\ne.jpg 652000 6862000\n"), &warnings);
  EXPECT_TRUE(other.empty());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("lambert.txt: CRS 'EPSG:2154' is not one fleetmap reads"),
            std::string::npos) << warnings[0];
  EXPECT_TRUE(ReadGeoFile(dir / "absent.txt", &warnings).empty());
}

// Issue 14: a GCP line with z = 1e300 reached the bundle adjustment and
// ended in a page of Ceres diagnostics.
TEST(LoadPhotoSet, AGcpLineWithAbsurdValuesIsIgnoredWithAWarning) {
  const fs::path dir = testing_util::FreshDir("gcp");
  TaggedPhoto(dir, "a.jpg");
  TaggedPhoto(dir, "b.jpg", [](PhotoTags* t) { t->lat_deg += 0.0001; });
  const PhotoSet first = LoadPhotoSet(dir, std::nullopt, 0.0, "");
  const std::string crs = "EPSG:" + std::to_string(first.frame.epsg());
  testing_util::WriteFile(dir / "gcp_list.txt", crs + "\n"
                          "440000 4449000 1e300 10 10 a.jpg gcp1\n"
                          "440000 4449000 700 10 10 a.jpg gcp2\n");
  const PhotoSet set = LoadPhotoSet(dir, std::nullopt, 0.0, dir / "gcp_list.txt");
  ASSERT_EQ(set.gcps.size(), 1u);
  EXPECT_EQ(set.gcps[0].name, "gcp2");
  bool warned = false;
  for (const std::string& w : set.warnings) {
    warned |= w.find("gcp_list.txt:2: the values are not a UTM point") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

// `path` without its EXIF tag `key`, as a tool that strips tags leaves it.
void StripTag(const fs::path& path, const std::string& key) {
  auto image = Exiv2::ImageFactory::open(path.string());
  image->readMetadata();
  Exiv2::ExifData& exif = image->exifData();
  const auto it = exif.findKey(Exiv2::ExifKey(key));
  ASSERT_NE(it, exif.end()) << key;
  exif.erase(it);
  image->writeMetadata();
}

// The warnings of `set` that hold `text`.
int WarningsWith(const PhotoSet& set, const std::string& text) {
  int n = 0;
  for (const std::string& w : set.warnings) n += w.find(text) != std::string::npos;
  return n;
}

// Issue 36, class 8: photos west of Greenwich whose E/W tags were stripped
// mapped 593 km east, in another UTM zone, without a warning. Now the set
// is refused as two sites, and the message names the photos that lost
// their hemisphere.
TEST(LoadPhotoSet, GeotagsWithoutTheirHemisphereAreNamedWhenTheSetIsRefusedAsTwoSites) {
  const fs::path dir = testing_util::FreshDir("hemisphere");
  TaggedPhoto(dir, "a.jpg");
  StripTag(TaggedPhoto(dir, "b.jpg", [](PhotoTags* t) { t->lat_deg += 0.0001; }),
           "Exif.GPSInfo.GPSLongitudeRef");
  StripTag(TaggedPhoto(dir, "c.jpg", [](PhotoTags* t) { t->lat_deg += 0.0002; }),
           "Exif.GPSInfo.GPSLongitudeRef");
  try {
    LoadPhotoSet(dir, std::nullopt, 0.0, "");
    ADD_FAILURE() << "two sites 593 km apart were loaded as one";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(dir.string() + ": the photos span 593.0 km (a.jpg to b.jpg): two sites, or "
                     "geotags that lie? fleetmap maps one site of at most 100 km"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("2 of 3 photos have EXIF GPS without its hemisphere (no GPSLongitudeRef): "
                     "b.jpg, c.jpg; they are read as north and east"),
              std::string::npos)
        << m;
  }
}

// Near the equator a lost N/S moves photos 67 km: mapped, and flagged.
TEST(LoadPhotoSet, ASetSplitAcrossTheEquatorIsFlagged) {
  const fs::path dir = testing_util::FreshDir("equator");
  TaggedPhoto(dir, "a.jpg", [](PhotoTags* t) { t->lat_deg = -0.3; });
  StripTag(TaggedPhoto(dir, "b.jpg", [](PhotoTags* t) { t->lat_deg = -0.3001; }),
           "Exif.GPSInfo.GPSLatitudeRef");
  const PhotoSet set = LoadPhotoSet(dir, std::nullopt, 0.0, "");
  EXPECT_EQ(WarningsWith(set, "1 of 2 photos have EXIF GPS without its hemisphere (no GPSLatitudeRef)"), 1);
  EXPECT_EQ(WarningsWith(set, "the photos lie in two UTM zones or hemispheres, 66.3 km apart at the "
                              "nearest: 1 photo(s) (b.jpg) are away from the other 1"),
            1)
      << ::testing::PrintToString(set.warnings);
}

// A survey across a zone's edge (0 degrees here) is one site: not flagged.
TEST(LoadPhotoSet, ASurveyAcrossAZonesEdgeIsNotFlagged) {
  const fs::path dir = testing_util::FreshDir("zone_edge");
  TaggedPhoto(dir, "a.jpg", [](PhotoTags* t) { t->lon_deg = -0.0002; });
  TaggedPhoto(dir, "b.jpg", [](PhotoTags* t) { t->lon_deg = 0.0002; });
  const PhotoSet set = LoadPhotoSet(dir, std::nullopt, 0.0, "");
  EXPECT_EQ(WarningsWith(set, "two UTM zones"), 0) << ::testing::PrintToString(set.warnings);
  EXPECT_EQ(WarningsWith(set, "hemisphere"), 0);
}

// Issue 36, class 5: photos of two sites 1 000 km apart, or a ground
// sampling distance of 1 mm over a field, ended in GDAL's "2437939200000
// bytes necessary" after the matching; 1e-9 m overflowed the raster's size.
TEST(MapSize, AMapPastTheLimitsSaysHowLargeAndTheFinestGsdThatFits) {
  EXPECT_NO_THROW(RequireMapWithinLimits(340, 220, 0.02));
  try {
    RequireMapWithinLimits(340, 220, 0.001);
    ADD_FAILURE() << "a map of 75 gigapixels was allowed";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find(
                  "the map would be 340000 x 220000 px (74.8 gigapixels) for 340 x 220 m at 0.10 cm a "
                  "pixel, more than the 10 gigapixels and 1000000 px a side fleetmap makes: set "
                  "mosaic.gsd_m (--gsd-m) to at least 0.0027 m"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(RequireMapWithinLimits(340, 220, 1e-9), Error);
  EXPECT_THROW(RequireMapWithinLimits(2e6, 10, 1.0), Error);  // a side of 2 million px
}

TEST(LoadPhotoSet, PhotosOfTwoSitesFarApartAreRefusedByName) {
  const fs::path dir = testing_util::FreshDir("two_sites");
  TaggedPhoto(dir, "a.jpg");
  TaggedPhoto(dir, "b.jpg", [](PhotoTags* t) { t->lat_deg += 0.0001; });
  TaggedPhoto(dir, "far.jpg", [](PhotoTags* t) { t->lat_deg += 9.0; });
  try {
    LoadPhotoSet(dir, std::nullopt, 0.0, "");
    ADD_FAILURE() << "two sites 1000 km apart were loaded as one";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find(": the photos span 999."), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(a.jpg to far.jpg)"), std::string::npos) << e.what();
  }
}

// Issue 36, class 6: photos still being copied while they were mapped gave
// a map with a grey third, "79 of 79 registered" and exit 0.
TEST(LoadPhotoSet, APhotoThatChangesOrAppearsAfterItWasReadStopsTheMap) {
  const fs::path dir = testing_util::FreshDir("changing");
  TaggedPhoto(dir, "a.jpg");
  const fs::path b = TaggedPhoto(dir, "b.jpg", [](PhotoTags* t) { t->lat_deg += 0.0001; });
  const PhotoSet set = LoadPhotoSet(dir, std::nullopt, 0.0, "");
  RequireUnchangedSince(set, dir);  // nothing changed
  const std::string bytes = testing_util::ReadFile(b);
  testing_util::WriteFile(b, bytes + std::string(1000, '\0'));  // the copy went on
  auto message = [&] {
    try {
      RequireUnchangedSince(set, dir);
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), 2);
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message().find(dir.string() + ": 1 photo(s) changed or went away since they were read "
                           "(b.jpg) while the photos were mapped: are they still being copied?"),
            std::string::npos)
      << message();
  fs::remove(b);
  TaggedPhoto(dir, "c.jpg");
  EXPECT_NE(message().find("1 photo(s) changed or went away since they were read (b.jpg), and 1 "
                           "image file(s) appeared (c.jpg)"),
            std::string::npos)
      << message();
}

TEST(ReadPhoto, APngWithASidecarGeotagAndTheConfiguredCameraIsAPhoto) {
  const fs::path dir = testing_util::FreshDir("png");
  const fs::path path = dir / "a.png";
  ASSERT_TRUE(cv::imwrite(path.string(), testing_util::SmallImage()));
  mission::Camera camera;
  camera.width_px = testing_util::SmallImage().cols;
  camera.height_px = testing_util::SmallImage().rows;
  const Geotag sidecar{40.19, -3.48, 700.0, false, 0.0, true, ""};
  std::string why;
  Geotag tag;
  const auto p = ReadPhoto(path, sidecar, camera, 0.0, &tag, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_EQ(p->width_px, camera.width_px);
  EXPECT_NEAR(p->focal_px, camera.FocalPx(), 1e-9);
  EXPECT_NEAR(tag.alt_m, 700.0, 1e-9);
}

TEST(ReadPhoto, AGeotagOutsideUtmIsRefusedWithTheValues) {
  const fs::path dir = testing_util::FreshDir("polar");
  std::string why;
  const auto p = ReadPhoto(TaggedPhoto(dir, "polar.jpg", [](PhotoTags* t) { t->lat_deg = 88.5; }),
                           std::nullopt, std::nullopt, 0.0, nullptr, &why);
  EXPECT_FALSE(p);
  EXPECT_NE(why.find("geotag is out of range (lat 88.5"), std::string::npos) << why;
}

TEST(ReadPhoto, AnImplausibleFocalLengthIsRefused) {
  const fs::path dir = testing_util::FreshDir("focal");
  std::string why;
  const auto p = ReadPhoto(
      TaggedPhoto(dir, "tele.jpg", [](PhotoTags* t) { t->focal_length_mm = 4000; }),
      std::nullopt, std::nullopt, 0.0, nullptr, &why);
  EXPECT_FALSE(p);
  EXPECT_NE(why.find("focal length"), std::string::npos) << why;
}


// A photo resized after capture keeps the camera's EXIF pixel dimensions
// (Seneca: 4000 x 3000 in EXIF, 3600 x 2700 in the file). It is used at
// its real size, its focal length scaled with it.
TEST(ReadPhoto, APhotoResizedAfterCaptureIsUsedAtItsRealSize) {
  const fs::path dir = testing_util::FreshDir("resized");
  std::string why;
  const auto p = ReadPhoto(TaggedPhoto(dir, "resized.jpg",
                                       [](PhotoTags* t) {
                                         t->width_px = 640;  // the camera's 10x larger frame
                                         t->height_px = 480;
                                       }),
                           std::nullopt, std::nullopt, 0.0, nullptr, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_EQ(p->width_px, 64);
  EXPECT_EQ(p->height_px, 48);
  // The sensor is 6.17 mm wide whatever the file's size: f = 4.5 / 6.17 x 64.
  EXPECT_NEAR(p->focal_px, 4.5 / 6.17 * 64, 0.05);
  EXPECT_EQ(p->focal_source, "focal-plane resolution");
}

// EXIF Orientation 6: the data is stored turned; every decode turns it back.
TEST(ReadPhoto, TheOrientationTagTurnsTheSizeAndTheFocalLength) {
  const fs::path dir = testing_util::FreshDir("orientation");
  PhotoTags t = testing_util::SmallPhotoTags();
  t.orientation = 6;
  t.sensor_height_mm = 6.17 * 48 / 64 * 1.1;  // pixels 10 % taller than wide
  const std::vector<unsigned char> bytes = WithExif(testing_util::SmallJpeg(), t);
  const fs::path path =
      testing_util::WriteFile(dir / "turned.jpg", std::string(bytes.begin(), bytes.end()));
  ASSERT_EQ(DecodeImage(path, cv::IMREAD_COLOR).cols, 48);  // OpenCV turns it
  std::string why;
  const auto p = ReadPhoto(path, std::nullopt, std::nullopt, 0.0, nullptr, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_EQ(p->width_px, 48);
  EXPECT_EQ(p->height_px, 64);
  const double fx_stored = 4.5 / 6.17 * 64, fy_stored = 4.5 / t.sensor_height_mm * 48;
  EXPECT_NEAR(p->focal_px, fy_stored, 0.05);
  EXPECT_NEAR(p->aspect, fx_stored / fy_stored, 1e-3);
}

TEST(ReadPhoto, ACameraInTheTableNeedsOnlyItsFocalLength) {
  const fs::path dir = testing_util::FreshDir("table");
  std::string why;
  const auto p = ReadPhoto(TaggedPhoto(dir, "p4p.jpg",
                                       [](PhotoTags* t) {
                                         t->make = "DJI";
                                         t->model = "FC6310";
                                         t->focal_length_mm = 8.8;
                                         t->sensor_width_mm = t->sensor_height_mm = 0;
                                       }),
                           std::nullopt, std::nullopt, 0.0, nullptr, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_NEAR(p->focal_px, 8.8 / 13.2 * 64, 0.01);
  EXPECT_EQ(p->focal_source, "camera table");
}

TEST(ReadPhoto, AnUnknownCameraTakesTheSensorWidthTheUserGives) {
  const fs::path dir = testing_util::FreshDir("unknown_camera");
  const fs::path path = TaggedPhoto(dir, "x.jpg", [](PhotoTags* t) {
    t->make = "Acme";
    t->model = "SkyCam 1";
    t->sensor_width_mm = t->sensor_height_mm = 0;
  });
  std::string why;
  EXPECT_FALSE(ReadPhoto(path, std::nullopt, std::nullopt, 0.0, nullptr, &why));
  EXPECT_NE(why.find("'Acme SkyCam 1' is not in fleetmap's table: give --sensor-width-mm"),
            std::string::npos)
      << why;
  const auto p = ReadPhoto(path, std::nullopt, std::nullopt, 6.17, nullptr, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_NEAR(p->focal_px, 4.5 / 6.17 * 64, 0.01);
}

// DJI writes the gimbal's angles and the height above take-off in XMP.
TEST(ReadPhoto, DjiXmpGivesTheHeadingTiltAndRelativeAltitude) {
  const fs::path dir = testing_util::FreshDir("dji_xmp");
  const fs::path path = TaggedPhoto(dir, "DJI_0001.jpg", [](PhotoTags* t) {
    t->has_heading = false;
    t->has_gimbal = true;
    t->gimbal_yaw_deg = -120.5;
    t->gimbal_pitch_deg = -85.0;
    t->has_relative_altitude = true;
    t->relative_altitude_m = 60.2;
    t->has_flight_yaw = true;
    t->flight_yaw_deg = 10.0;
  });
  std::string why;
  const auto tags = ReadPhotoTags(path, &why);
  ASSERT_TRUE(tags) << why;
  EXPECT_TRUE(tags->has_gimbal);
  EXPECT_NEAR(tags->flight_yaw_deg, 10.0, 1e-9);
  const auto p = ReadPhoto(path, std::nullopt, std::nullopt, 0.0, nullptr, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_TRUE(p->has_heading);
  EXPECT_NEAR(p->heading_deg, -120.5, 1e-9);  // the gimbal's, not the aircraft's
  EXPECT_TRUE(p->has_attitude);
  EXPECT_NEAR(p->pitch_deg, -85.0, 1e-9);
  EXPECT_TRUE(p->has_relative_altitude);
  EXPECT_NEAR(p->relative_altitude_m, 60.2, 1e-9);
}

TEST(ReadPhoto, APhotoWithoutAltitudeIsUsedWithoutOne) {
  const fs::path dir = testing_util::FreshDir("no_altitude");
  std::string why;
  const auto p = ReadPhoto(TaggedPhoto(dir, "a.jpg", [](PhotoTags* t) { t->has_altitude = false; }),
                           std::nullopt, std::nullopt, 0.0, nullptr, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_FALSE(p->has_altitude);
}

}  // namespace
}  // namespace fleetmap::imaging
