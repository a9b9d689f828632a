// Real photos: nine of OpenDroneMap's Seneca set (tests/data/seneca), bytes
// and EXIF as shipped, and six DJI photos of Brighton Beach
// (tests/data/brighton), halved.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

#include "tests/support/chromium.h"
#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

namespace fs = std::filesystem;

// Every photo says 4000 x 3000 px in EXIF and holds 3600 x 2700: before
// fleetmap used the decoded size, all nine were skipped and the run ended
// with "0 usable photo(s)".
// Each file below `dir` with its size and time: the photo folder as the
// user left it (issue 36, class 4: nothing is written beside the inputs).
std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> Listing(const fs::path& dir) {
  std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    files[e.path().string()] = {e.is_regular_file() ? e.file_size() : 0, e.last_write_time()};
  }
  return files;
}

TEST(RealPhotos, SenecaMapsFromAFreshCloneInItsUtmZoneAtItsOwnResolution) {
  const fs::path out = testing_util::FreshDir("seneca_out");
  const auto inputs_before = Listing(testing_util::SourcePath("tests/data/seneca"));
  const auto r = testing_util::RunFleetmap(
      {"mosaic", "--images", testing_util::SourcePath("tests/data/seneca/images"), "-o",
       out.string(), "--band-order", "NGB"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "map" / "quality.json");
  const nlohmann::json q = nlohmann::json::parse(in);
  // 8 of 9: IMG_0500 (bare soil and a field edge) ties in only with more
  // than the 2 000 strongest features a photo (7 of 9 with those alone).
  EXPECT_GE(q["photos_registered"].get<int>(), 8) << q.dump(1);
  EXPECT_GE(q["largest_component"].get<int>(), 8);
  // The groups are of registered photos: IMG_0506, with too few tie
  // points, is not a group of its own (it was, and "2 component(s)" read
  // as a block in two pieces).
  EXPECT_EQ(q["components"].get<int>(), 1);
  EXPECT_EQ(q["largest_component"].get<int>(), q["photos_registered"].get<int>());
  EXPECT_LT(q["reprojection_rms_px"].get<double>(), 1.5);
  // The fields are not flat: with each tie point at its own height the
  // block fits better per degree of freedom (0.82 px against 0.98 on the
  // plane), and the map is on the surface fitted to them and to the seam
  // tie points.
  const nlohmann::json& heights = q["tie_point_heights"];
  EXPECT_EQ(heights["model"], "free") << heights;
  EXPECT_LT(heights["free_sigma_px"].get<double>(), 0.9 * heights["plane_sigma_px"].get<double>());
  EXPECT_EQ(q["ground"]["model"], "surface") << q["ground"];
  EXPECT_GT(q["ground"]["seam_tie_points"]["added"].get<int>(),
            q["ground"]["seam_tie_points"]["tried"].get<int>() / 2);
  // The fixed wing banks: its pairs disagree with the geotags by more than
  // 2 m GPS and 10 % of the height allow. The allowance now widens to the
  // disagreements' own spread; with the fixed one, 2 of these 8 pairs
  // (and 115 of 430 on all 167 photos) were dropped.
  EXPECT_EQ(q["pairs_rejected_geotag"].get<int>(), 0);
  GDALAllRegister();
  GDALDataset* map =
      static_cast<GDALDataset*>(GDALOpen((out / "map" / "mosaic.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(map, nullptr);
  const OGRSpatialReference* srs = map->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  EXPECT_STREQ(srs->GetAuthorityCode(nullptr), "32617");  // UTM 17N, Ohio
  double gt[6];
  ASSERT_EQ(map->GetGeoTransform(gt), CE_None);
  EXPECT_NEAR(gt[1], 0.025, 0.004);  // ~2.5 cm, the photos' own GSD
  const int map_width = map->GetRasterXSize();
  const double map_gsd = gt[1];
  GDALClose(map);
  // The camera records near-infrared in its red channel: the NDVI spans
  // bare soil and road (below 0) to the lawns and the ditch (above 0.2).
  const nlohmann::json& v = q["vegetation_index"];
  EXPECT_EQ(v["index"], "NDVI");
  EXPECT_LT(v["p2"].get<double>(), -0.1);
  EXPECT_GT(v["p98"].get<double>(), 0.2);
  GDALDataset* ndvi =
      static_cast<GDALDataset*>(GDALOpen((out / "map" / "vegetation.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(ndvi, nullptr);
  // At mosaic.vegetation_gsd_m (0.1 m): the map's grid, 4 times coarser.
  EXPECT_NEAR(v["gsd_m"].get<double>(), 0.1, 0.01);
  const int factor = static_cast<int>(std::lround(v["gsd_m"].get<double>() / map_gsd));
  EXPECT_EQ(ndvi->GetRasterXSize(), (map_width + factor - 1) / factor);
  EXPECT_STREQ(ndvi->GetSpatialRef()->GetAuthorityCode(nullptr), "32617");
  GDALClose(ndvi);

  // Every photo is in the map or listed with its reason, once, and no
  // warning gives a listed photo another fate.
  const nlohmann::json& gone = q["photos_not_in_map"];
  EXPECT_EQ(static_cast<int>(gone.size()),
            q["photos_input"].get<int>() - q["photos_in_map"].get<int>()) << q.dump(1);
  for (const nlohmann::json& p : gone) {
    const std::string name = p["photo"];
    EXPECT_FALSE(p["reason"].get<std::string>().empty()) << name;
    for (const nlohmann::json& w : q["warnings"]) {
      const std::string text = w;
      EXPECT_TRUE(text.find(name) == std::string::npos ||
                  text.find("placed by its geotags") == std::string::npos)
          << name << " is left out, but: " << text;
    }
  }

  // The report, as run's: the map, the index's legend, the photos not in
  // the map; no mission tables.
  const fs::path html = out / "report" / "index.html";
  const std::string page = testing_util::ReadFile(html);
  EXPECT_NE(page.find("<title>fleetmap map: seneca</title>"), std::string::npos);
  const std::string ground = "orthorectified onto</td><td>the " +
                             q["ground"]["model"].get<std::string>() + " (surface in map/dsm.tif";
  for (const std::string& part :
       {std::string("Vegetation index: NDVI"), std::string("class=\"ramp\""),
        std::string("seam misalignment"), ground, std::string("tie points' heights"),
        std::string("Photos not in the map"), std::string("\"vegetation\":{\"bounds\"")}) {
    EXPECT_NE(page.find(part), std::string::npos) << part;
  }
  for (const nlohmann::json& p : gone) {
    EXPECT_NE(page.find(p["photo"].get<std::string>()), std::string::npos) << p;
  }
  for (const char* absent : {"Tables VII and VIII", "Table A.1", "chart_altitude"}) {
    EXPECT_EQ(page.find(absent), std::string::npos) << absent;
  }
  const fs::path shot =
      testing_util::ExpectOpensInChromium(html, testing_util::FreshDir("seneca_chromium"));
  EXPECT_GT(fs::file_size(shot), 50000u);

  // The same command again, into its own folder, maps the same bytes. It
  // was refused: "OUT/report: this folder holds a mission's outputs".
  const std::string first_map = testing_util::ReadFile(out / "map" / "mosaic.tif");
  const auto again = testing_util::RunFleetmap(
      {"mosaic", "--images", testing_util::SourcePath("tests/data/seneca/images"), "-o",
       out.string(), "--band-order", "NGB"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(testing_util::ReadFile(out / "map" / "mosaic.tif") == first_map);
  EXPECT_EQ(Listing(testing_util::SourcePath("tests/data/seneca")), inputs_before)
      << "a file was written or changed beside the photos";
}

// A photo is decoded for a block only where it composes part of it. The
// fixed wing's footprints are tilted, so their boxes meet many blocks that
// a nearer photo covers. Decoding the photos for those too overflowed a
// cache of six of these photos (180 MB; each is 27.8 MB decoded) and made
// 10 decodes for the 7 photos in the map. Since the seam tie points the
// map is on the fitted surface, and one batch of blocks needs seven of
// them at once (194.7 MB): a cache of 200 MB.
TEST(RealPhotos, EachSenecaPhotoIsDecodedOnceForTheMapInACacheOfSixPhotos) {
  const fs::path out = testing_util::FreshDir("seneca_cache_out");
  const auto r = testing_util::RunFleetmap({"mosaic", "--images",
                                            testing_util::SourcePath("tests/data/seneca/images"),
                                            "-o", out.string(), "--cache-mb", "200"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream qin(out / "map" / "quality.json"), tin(out / "timing.json");
  const nlohmann::json q = nlohmann::json::parse(qin), t = nlohmann::json::parse(tin);
  EXPECT_EQ(t["mosaic"]["photo_decodes"].get<int>(), q["photos_in_map"].get<int>()) << t.dump(1);
  EXPECT_LE(t["mosaic"]["peak_cache_mb"].get<double>(), 200.0);
}

// Two strips flown in opposite directions over sand and grass: ORB's
// strongest matches do not hold there, and the block is matched again
// with AKAZE. Before (d49f61d) three of the six were left out with
// "matches too few others (0 tie points)".
TEST(RealPhotos, DjiStripsFlownBothWaysOverSandMapWhole) {
  const fs::path out = testing_util::FreshDir("brighton_out");
  const auto r = testing_util::RunFleetmap(
      {"mosaic", "--images", testing_util::SourcePath("tests/data/brighton/images"), "-o",
       out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "map" / "quality.json");
  const nlohmann::json q = nlohmann::json::parse(in);
  EXPECT_EQ(q["photos_in_map"].get<int>(), 6) << q.dump(1);
  EXPECT_EQ(q["largest_component"].get<int>(), 6);
  EXPECT_EQ(q["features"], "akaze") << q["features_reason"];
  EXPECT_LT(q["reprojection_rms_px"].get<double>(), 1.0);
  // The DJI geotags are good to about a metre; 8.9 m when half the block
  // was missing.
  EXPECT_LT(q["gps_residual_rms_m"].get<double>(), 1.5);
  EXPECT_LT(q["seam_misalignment_px"]["rms"].get<double>(), 2.0);
}

}  // namespace
}  // namespace fleetmap::imaging
