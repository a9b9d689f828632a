// `fleetmap check`: a flight's photos against its plan (issue 37).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "imaging/exif_tags.h"
#include "mission/plane_geometry.h"
#include "pipeline/config/config.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_util::RunFleetmap;

// The photos of the reduced Belmonte job, made once.
class CheckRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new fs::path(fs::path(::testing::TempDir()) / ("fleetmap_check_run_" + std::to_string(::getpid())));
    fs::remove_all(*out_);
    const auto r = RunFleetmap({"capture", Mission(), "-o", out_->string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*out_);
    delete out_;
  }
  static std::string Mission() { return testing_util::SourcePath("tests/data/belmonte_small.yaml"); }
  static fs::path Images() { return *out_ / "images"; }
  static json Summary(const fs::path& out) {
    std::ifstream in(out / "check" / "summary.json");
    return json::parse(in);
  }
  // photos.csv as photo name -> column -> value.
  static std::map<std::string, std::map<std::string, std::string>> Photos(const fs::path& out) {
    std::ifstream in(out / "check" / "photos.csv");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header = Split(line);
    std::map<std::string, std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
      const std::vector<std::string> f = Split(line);
      for (size_t k = 0; k < header.size() && k < f.size(); ++k) rows[f[0]][header[k]] = f[k];
    }
    return rows;
  }
  static std::vector<std::string> Split(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) out.push_back(f);
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
  }
  static fs::path* out_;
};
fs::path* CheckRun::out_ = nullptr;

// A copy of `from` as a JPEG with its EXIF (time, camera, geotag) kept.
void Rewrite(const fs::path& from, const fs::path& to, const std::function<void(cv::Mat*)>& change) {
  cv::Mat img = cv::imread(from.string(), cv::IMREAD_COLOR);
  change(&img);
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", img, jpeg, {cv::IMWRITE_JPEG_QUALITY, 92});
  std::string why;
  const auto tags = imaging::ReadPhotoTags(from, &why);
  ASSERT_TRUE(tags) << why;
  const std::vector<unsigned char> out = imaging::WithExif(jpeg, *tags);
  std::ofstream(to, std::ios::binary).write(reinterpret_cast<const char*>(out.data()), out.size());
}

TEST_F(CheckRun, IntactPhotosCoverThePlanAndFlagNothing) {
  const fs::path out = testing_util::FreshDir("out");
  const auto r = RunFleetmap({"check", Mission(), "--images", Images().string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json s = Summary(out)["check"];
  EXPECT_EQ(s["result"], "covered");
  EXPECT_EQ(s["flagged_photos"].size(), 0u) << s["flagged_photos"];
  EXPECT_EQ(s["plan"]["covered_cells"], s["plan"]["target_cells"]);
  EXPECT_EQ(s["plan"]["capture_points_without_photo"].size(), 0u);
  EXPECT_EQ(s["plan"]["photos_off_plan"].size(), 0u);
  EXPECT_FALSE(fs::exists(out / "check" / "refly"));
  for (const char* f : {"photos.csv", "footprints.geojson", "cells.geojson", "gaps.geojson",
                        "gaps.kml", "preview.tif", "index.html", "timing.json"}) {
    EXPECT_TRUE(fs::exists(out / "check" / f)) << f;
  }
}

// The issue's test: a tenth of the photos deleted (a strip's end and
// scattered ones), five blurred (Gaussian, sigma 3 px) and two darkened.
// The lowest layer's photos (av1) are the ones changed: each of its cells
// is held by its own photo alone, so the cells to find are known.
TEST_F(CheckRun, FindsExactlyTheDeletedBlurredAndDarkenedPhotos) {
  const fs::path intact = testing_util::FreshDir("intact");
  ASSERT_EQ(RunFleetmap({"check", Mission(), "--images", Images().string(), "-o", intact.string()}).exit_code, 0);
  const auto cell_of = Photos(intact);
  const std::vector<std::string> deleted = {"av1_001.jpg", "av1_002.jpg", "av1_003.jpg",
                                            "av1_004.jpg", "av1_009.jpg", "av1_014.jpg",
                                            "av1_019.jpg", "av1_022.jpg"};
  const std::vector<std::string> blurred = {"av1_006.jpg", "av1_011.jpg", "av1_016.jpg",
                                            "av1_017.jpg", "av1_021.jpg"};
  const std::vector<std::string> darkened = {"av1_008.jpg", "av1_013.jpg"};
  const fs::path images = testing_util::FreshDir("images");
  for (const auto& e : fs::directory_iterator(Images())) {
    const std::string name = e.path().filename().string();
    auto in = [&](const std::vector<std::string>& v) { return std::count(v.begin(), v.end(), name) > 0; };
    if (in(deleted)) continue;
    if (in(blurred)) {
      Rewrite(e.path(), images / name, [](cv::Mat* m) { cv::GaussianBlur(*m, *m, cv::Size(), 3.0); });
    } else if (in(darkened)) {
      Rewrite(e.path(), images / name, [](cv::Mat* m) { m->convertTo(*m, -1, 0.35); });
    } else {
      fs::copy_file(e.path(), images / name);
    }
  }
  fs::copy_file(*out_ / "geo.txt", images / "geo.txt");
  const fs::path out = testing_util::FreshDir("out");
  const auto r = RunFleetmap({"check", Mission(), "--images", images.string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 6) << r.out << r.err;
  const json s = Summary(out)["check"];
  std::set<std::string> flagged, want_flagged(blurred.begin(), blurred.end());
  want_flagged.insert(darkened.begin(), darkened.end());
  for (const json& f : s["flagged_photos"]) {
    flagged.insert(f["photo"].get<std::string>());
    const std::string name = f["photo"], kind = f["flags"][0]["kind"];
    EXPECT_EQ(kind, std::count(blurred.begin(), blurred.end(), name) ? "blurred" : "dark") << name;
    EXPECT_EQ(f["flags"].size(), 1u) << f;
  }
  EXPECT_EQ(flagged, want_flagged);
  std::set<std::string> missed, weak, want_missed, want_weak, without, want_without;
  for (const std::string& n : deleted) want_missed.insert(cell_of.at(n).at("cell"));
  for (const std::string& n : want_flagged) want_weak.insert(cell_of.at(n).at("cell"));
  for (const std::string& n : deleted) want_without.insert(cell_of.at(n).at("capture_point"));
  for (const json& c : s["plan"]["cells"]["missed"]) missed.insert(c.get<std::string>());
  for (const json& c : s["plan"]["cells"]["weak"]) weak.insert(c.get<std::string>());
  for (const json& p : s["plan"]["capture_points_without_photo"]) {
    without.insert(p["vehicle"].get<std::string>() + "#" + std::to_string(p["seq"].get<int>()));
  }
  // A deleted photo's cell is missed, or weak where a photo of a higher
  // layer holds it with less than the asked overlap; a flagged one's weak.
  std::set<std::string> gaps = missed, want_gaps = want_missed;
  gaps.insert(weak.begin(), weak.end());
  want_gaps.insert(want_weak.begin(), want_weak.end());
  EXPECT_EQ(gaps, want_gaps);
  for (const std::string& c : missed) EXPECT_TRUE(want_missed.count(c)) << c;
  for (const std::string& c : want_weak) EXPECT_TRUE(weak.count(c)) << c;
  EXPECT_EQ(without, want_without);
  EXPECT_EQ(s["plan"]["photos_off_plan"].size(), 0u);
  EXPECT_EQ(s["photos"], 79 - deleted.size());

  // The re-fly plan: av1 alone, one photo at each gap, as the other plans.
  const json refly = s["plan"]["refly"];
  ASSERT_EQ(refly["vehicles"].size(), 1u) << refly;
  EXPECT_EQ(refly["vehicles"][0]["id"], "av1");
  EXPECT_EQ(refly["vehicles"][0]["cells"], want_gaps.size());
  std::ifstream in(out / "check" / "refly" / "av1.plan");
  const json plan = json::parse(in);
  EXPECT_EQ(plan["fileType"], "Plan");
  const json& items = plan["mission"]["items"];
  EXPECT_EQ(items.front()["command"], 22);
  EXPECT_EQ(items.back()["command"], 21);
  const Config config = LoadConfig(Mission());
  mission::Ring fence;
  for (const json& c : plan["geoFence"]["polygons"][0]["polygon"]) {
    fence.push_back(config.mission.frame.ToUtm({c[0].get<double>(), c[1].get<double>()}));
  }
  int triggers = 0, id = 0;
  for (const json& it : items) {
    EXPECT_EQ(it["doJumpId"], ++id);
    triggers += it["command"] == 2000;
    if (it["frame"] != 3) continue;
    EXPECT_TRUE(mission::InsideRing(
        config.mission.frame.ToUtm({it["params"][4].get<double>(), it["params"][5].get<double>()}), fence));
  }
  EXPECT_EQ(triggers, refly["vehicles"][0]["cells"].get<int>());
  // Flown as `simulate` flies it, its photos fill every gap.
  EXPECT_EQ(refly["simulated"]["qos_flown"], 1.0) << refly["simulated"];
  EXPECT_EQ(refly["simulated"]["target_cells"], want_gaps.size());
  EXPECT_EQ(refly["simulated"]["errors"].size(), 0u);
  std::ifstream gaps_in(out / "check" / "gaps.geojson");
  const json gaps_file = json::parse(gaps_in);
  EXPECT_EQ(gaps_file["features"].size(), want_gaps.size());
}

TEST_F(CheckRun, WithoutAMissionFlagsThePhotosAlone) {
  const fs::path images = testing_util::FreshDir("images");
  for (const auto& e : fs::directory_iterator(Images())) {
    const std::string name = e.path().filename().string();
    if (name.rfind("av2_", 0) != 0) continue;
    if (name == "av2_005.jpg") {
      Rewrite(e.path(), images / name, [](cv::Mat* m) { cv::GaussianBlur(*m, *m, cv::Size(), 3.0); });
    } else {
      fs::copy_file(e.path(), images / name);
    }
  }
  // A photo copied twice off the card: the same second, the same spot.
  fs::copy_file(Images() / "av2_010.jpg", images / "av2_010_copy.jpg");
  const fs::path out = testing_util::FreshDir("out");
  const auto r = RunFleetmap({"check", "--images", images.string(), "--height-m", "50", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 6) << r.out << r.err;
  const json s = Summary(out)["check"];
  ASSERT_EQ(s["flagged_photos"].size(), 2u) << s["flagged_photos"];
  std::map<std::string, std::string> kinds;
  for (const json& f : s["flagged_photos"]) kinds[f["photo"]] = f["flags"][0]["kind"];
  EXPECT_EQ(kinds["av2_005.jpg"], "blurred") << s["flagged_photos"];
  EXPECT_EQ(kinds["av2_010_copy.jpg"], "duplicate") << s["flagged_photos"];
  EXPECT_FALSE(s.contains("plan"));
  EXPECT_GE(s["strips"].size(), 3u);
}

TEST_F(CheckRun, PhotosOfAnotherFieldAreRefused) {
  // The square mission 30 km north: its plan and these photos never meet.
  const fs::path dir = testing_util::FreshDir("mission");
  std::string text = testing_util::kValid;
  for (const char* lat : {"40.1890", "40.1910", "40.1900", "40.1901", "40.1889"}) {
    for (size_t at = text.find(lat); at != std::string::npos; at = text.find(lat, at + 1)) {
      text.replace(at, 4, "40.4");
    }
  }
  const fs::path mission = testing_util::WriteFile(dir / "far.yaml", text);
  const fs::path out = testing_util::FreshDir("out");
  const auto r = RunFleetmap({"check", mission.string(), "--images", Images().string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("another field"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "check"));
}

TEST(Check, PhotosWithoutGeotagsAreRefused) {
  const fs::path images = testing_util::FreshDir("images");
  cv::imwrite((images / "a.jpg").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(60, 120, 90)));
  cv::imwrite((images / "b.jpg").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(60, 120, 90)));
  const fs::path out = testing_util::FreshDir("out");
  const auto r = RunFleetmap({"check", "--images", images.string(), "--height-m", "40", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("a.jpg: skipped, no GPS geotag"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("error: check: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(out / "check"));
}

TEST(Check, AVehicleTheMissionDoesNotHaveIsRefused) {
  const fs::path out = testing_util::FreshDir("out");
  const auto r = RunFleetmap({"check", testing_util::SourcePath("tests/data/belmonte_small.yaml"),
                              "--images", out.string(), "--vehicles", "av9", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("no vehicle 'av9' in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(its vehicles: av1, av2, av3)"), std::string::npos) << r.err;
}

TEST(Check, AFolderThatIsNotOneIsRefused) {
  const fs::path out = testing_util::FreshDir("out");
  const auto r = RunFleetmap({"check", "--images", (out / "nowhere").string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("nowhere: no such folder"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fleetmap::pipeline
