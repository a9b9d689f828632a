#include <fcntl.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "imaging/exif_tags.h"
#include "tests/support/chromium.h"
#include "tests/support/report_page.h"
#include "tests/support/rings.h"
#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

namespace fs = std::filesystem;
using testing_util::RunFleetmap;

// One mapping run of the reduced Belmonte job, shared by the tests.
class MosaicRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new fs::path(fs::path(::testing::TempDir()) /
                        ("fleetmap_mosaic_run_" + std::to_string(::getpid())));
    fs::remove_all(*out_);
    result_ = new testing_util::CliResult(RunFleetmap(
        {"run", testing_util::SourcePath("tests/data/belmonte_small.yaml"), "-o",
         out_->string()}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*out_);
    delete out_;
    delete result_;
  }
  static nlohmann::json Quality() {
    std::ifstream in(*out_ / "map" / "quality.json");
    return nlohmann::json::parse(in);
  }
  static fs::path* out_;
  static testing_util::CliResult* result_;
};
fs::path* MosaicRun::out_ = nullptr;
testing_util::CliResult* MosaicRun::result_ = nullptr;

TEST_F(MosaicRun, MapsTheWholeFieldInOneBlock) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const nlohmann::json q = Quality();
  EXPECT_EQ(q["components"], 1);
  EXPECT_EQ(q["photos_registered"], q["photos_usable"]);
  EXPECT_GT(q["photos_usable"].get<int>(), 50);
  EXPECT_GT(q["coverage_pct"].get<double>(), 99.0);
  EXPECT_LT(q["reprojection_rms_px"].get<double>(), 1.5);
  EXPECT_GT(q["pairs_used"].get<int>(), q["photos_usable"].get<int>());
}

TEST_F(MosaicRun, IsAccurateAgainstTheGroundTruth) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const nlohmann::json q = Quality();
  // With GCPs: checkpoints within 2 GSD; seams within half a pixel.
  EXPECT_GE(q["checkpoints"]["count"].get<int>(), 5);
  EXPECT_LT(q["checkpoints"]["rms_gsd"].get<double>(), 2.0) << q["checkpoints"];
  EXPECT_LT(q["seam_misalignment_px"]["rms"].get<double>(), 0.5) << q["seam_misalignment_px"];
  EXPECT_GT(q["seam_misalignment_px"]["count"].get<int>(), 50);
  std::ifstream in(*out_ / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["mosaic"]["checkpoints"], q["checkpoints"]);
  EXPECT_TRUE(summary.contains("imaging"));
  // fleetmap run times every stage, in timing.json.
  EXPECT_FALSE(summary.contains("timing"));
  std::ifstream tin(*out_ / "timing.json");
  const nlohmann::json timing = nlohmann::json::parse(tin);
  for (const char* stage : {"plan", "simulate", "capture", "mosaic", "report"}) {
    ASSERT_TRUE(timing.contains(stage)) << stage;
    EXPECT_GT(timing[stage]["time_s"].get<double>(), 0.0) << stage;
    EXPECT_GT(timing[stage]["peak_memory_mb"].get<double>(), 10.0) << stage;
  }
  EXPECT_GT(timing["mosaic"]["bundle_s"].get<double>(), 0.0);
  EXPECT_GT(timing["capture"]["photos_s"].get<double>(), 0.0);
}

TEST_F(MosaicRun, WritesACloudOptimizedGeoTiffWithAlphaAndOverviews) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  GDALAllRegister();
  const fs::path tif = *out_ / "map" / "mosaic.tif";
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(tif.c_str(), GDAL_OF_RASTER));
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->GetRasterCount(), 4);
  EXPECT_EQ(ds->GetRasterBand(4)->GetColorInterpretation(), GCI_AlphaBand);
  EXPECT_GE(ds->GetRasterBand(1)->GetOverviewCount(), 1);
  EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32630");
  const char* layout = ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE");
  ASSERT_TRUE(layout);
  EXPECT_STREQ(layout, "COG");
  double gt[6];
  ds->GetGeoTransform(gt);
  EXPECT_NEAR(gt[1], Quality()["gsd_m"].get<double>(), 1e-5);
  EXPECT_FALSE(fs::exists(*out_ / ".map.partial"));
  // fleetmap makes the overviews itself, block by block: each level is the
  // map averaged down (here: the red band, where all the pixels averaged
  // have data).
  const int levels = ds->GetRasterBand(1)->GetOverviewCount();
  const int width = ds->GetRasterXSize(), height = ds->GetRasterYSize();
  std::vector<uint8_t> red(static_cast<size_t>(width) * height), alpha(red.size());
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, width, height, red.data(), width,
                                           height, GDT_Byte, 0, 0, nullptr),
            CE_None);
  ASSERT_EQ(ds->GetRasterBand(4)->RasterIO(GF_Read, 0, 0, width, height, alpha.data(), width,
                                           height, GDT_Byte, 0, 0, nullptr),
            CE_None);
  for (int level = 0; level < levels; ++level) {
    const int f = 2 << level;
    GDALRasterBand* ov = ds->GetRasterBand(1)->GetOverview(level);
    const int w = ov->GetXSize(), h = ov->GetYSize();
    EXPECT_EQ(w, (width + f - 1) / f);
    EXPECT_EQ(h, (height + f - 1) / f);
    std::vector<uint8_t> ours(static_cast<size_t>(w) * h);
    ASSERT_EQ(ov->RasterIO(GF_Read, 0, 0, w, h, ours.data(), w, h, GDT_Byte, 0, 0, nullptr),
              CE_None);
    double diff = 0;
    int count = 0;
    for (int y = 0; y < height / f; y += 3) {
      for (int x = 0; x < width / f; x += 3) {
        double sum = 0;
        bool whole = true;
        for (int j = 0; j < f && whole; ++j) {
          for (int i = 0; i < f; ++i) {
            const size_t at = static_cast<size_t>(y * f + j) * width + x * f + i;
            whole = whole && alpha[at] == 255;
            sum += red[at];
          }
        }
        if (!whole) continue;
        diff += std::abs(sum / (f * f) - ours[static_cast<size_t>(y) * w + x]);
        ++count;
      }
    }
    ASSERT_GT(count, 20) << "level " << level;
    EXPECT_LT(diff / count, 1.0) << "level " << level;
  }
}

TEST_F(MosaicRun, ARerunMapsThePhotosAlreadyThereIntoTheSameBytes) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string before = testing_util::ReadFile(*out_ / "map" / "mosaic.tif");
  auto again = RunFleetmap({"mosaic", testing_util::SourcePath("tests/data/belmonte_small.yaml"),
                            "-o", out_->string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("using the photos in"), std::string::npos) << again.out;
  EXPECT_EQ(Quality()["components"], 1);
  // Deterministic: the same photos give the same map, byte for byte.
  EXPECT_TRUE(before == testing_util::ReadFile(*out_ / "map" / "mosaic.tif"));
}

TEST_F(MosaicRun, BadPhotosAreSkippedByNameAndTheRestMapped) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path dir = testing_util::FreshDir("bad_photos");
  int copied = 0;
  for (const auto& e : fs::directory_iterator(*out_ / "images")) {
    if (e.path().extension() == ".jpg") {
      fs::copy_file(e.path(), dir / e.path().filename());
      ++copied;
    }
  }
  // No cameras.csv: the geotags come from EXIF, as with any drone's photos.
  const std::string good = testing_util::ReadFile(dir / "av1_001.jpg");
  testing_util::WriteFile(dir / "corrupt.jpg", "\xff\xd8\xff\xe0 this is not a JPEG");
  testing_util::WriteFile(dir / "truncated.jpg", good.substr(0, good.size() / 3));
  cv::imwrite((dir / "untagged.jpg").string(), cv::imread((dir / "av1_002.jpg").string()));
  // Names and links a copied folder may hold (issue 14: each once ended
  // the run with an uncaught exception): a name that is not UTF-8, a link
  // to itself, a link to nothing.
  testing_util::WriteFile(dir / "caf\xe9.jpg", "not a photo");
  fs::create_symlink("loop.jpg", dir / "loop.jpg");
  fs::create_symlink("nowhere.jpg", dir / "gone.jpg");
  // A warning that is not about a photo, which photos_input once counted.
  testing_util::WriteFile(dir / "gcp_list.txt", "EPSG:4326\n");
  const fs::path out = testing_util::FreshDir("bad_photos_out");
  auto r = RunFleetmap({"mosaic", "--images", dir.string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"corrupt.jpg: skipped", "truncated.jpg: skipped, the JPEG is truncated",
                           "untagged.jpg: skipped, no GPS geotag", "caf\\xe9.jpg: skipped",
                           "loop.jpg: skipped, Too many levels of symbolic links",
                           "gone.jpg: skipped, No such file or directory"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name << "\n" << r.out;
  }
  std::ifstream in(out / "map" / "quality.json");
  const nlohmann::json q = nlohmann::json::parse(in);
  EXPECT_EQ(q["photos_usable"].get<int>(), copied);
  EXPECT_EQ(q["photos_input"].get<int>(), copied + 6);  // the links count as skipped
  EXPECT_NE(r.out.find("gcp_list.txt: CRS 'EPSG:4326'"), std::string::npos) << r.out;
  EXPECT_EQ(q["components"], 1);
  // Each skipped file is listed once, with its reason, for the report.
  std::vector<std::string> listed;
  for (const nlohmann::json& p : q["photos_not_in_map"]) listed.push_back(p["photo"]);
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, (std::vector<std::string>{"caf\\xe9.jpg", "corrupt.jpg", "gone.jpg", "loop.jpg",
                                               "truncated.jpg", "untagged.jpg"}))
      << q["photos_not_in_map"].dump(1);
}

TEST_F(MosaicRun, PhotosWithOnlyPositionAndFocalLengthInExif) {
  // As from a consumer camera: EXIF GPS position and focal length (35 mm
  // equivalent), no heading, no sidecar; the heading comes from the pairs.
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path dir = testing_util::FreshDir("exif_only");
  int copied = 0;
  for (const auto& e : fs::directory_iterator(*out_ / "images")) {
    if (e.path().extension() != ".jpg") continue;
    std::string why;
    std::optional<PhotoTags> tags = ReadPhotoTags(e.path(), &why);
    ASSERT_TRUE(tags) << why;
    tags->has_heading = false;
    tags->sensor_width_mm = tags->sensor_height_mm = 0;  // no focal-plane resolution
    const std::string bytes = testing_util::ReadFile(e.path());
    // Re-encode without the old EXIF block, then tag.
    std::vector<unsigned char> plain;
    cv::imencode(".jpg", cv::imread(e.path().string()), plain, {cv::IMWRITE_JPEG_QUALITY, 92});
    const std::vector<unsigned char> tagged = WithExif(plain, *tags);
    testing_util::WriteFile(dir / e.path().filename(), std::string(tagged.begin(), tagged.end()));
    ++copied;
  }
  const fs::path out = testing_util::FreshDir("exif_only_out");
  auto r = RunFleetmap({"mosaic", "--images", dir.string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "map" / "quality.json");
  const nlohmann::json q = nlohmann::json::parse(in);
  EXPECT_EQ(q["photos_registered"].get<int>(), copied);
  EXPECT_EQ(q["components"], 1);
  EXPECT_LT(q["seam_misalignment_px"]["rms"].get<double>(), 0.5);
}

// A consumer set: the GPS altitudes drift up by 100 m from the first photo
// to the last, and two photos of the climb (taken at half the survey's
// height: the centre of a survey photo, enlarged twice) come first.
// Before, the run stopped with exit 4: "its altitude ... is not above the
// ground found from the photos".
TEST_F(MosaicRun, AConsumerSetWithDriftingAltitudesAndClimbPhotosMapsWithoutManualSteps) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path dir = testing_util::FreshDir("drifting");
  std::vector<fs::path> photos;
  for (const auto& e : fs::directory_iterator(*out_ / "images")) {
    if (e.path().extension() == ".jpg") photos.push_back(e.path());
  }
  std::vector<std::pair<std::string, fs::path>> by_time;
  for (const fs::path& p : photos) {
    std::string why;
    by_time.push_back({ReadPhotoTags(p, &why)->date_time + p.filename().string(), p});
  }
  std::sort(by_time.begin(), by_time.end());
  const size_t n = by_time.size();
  ASSERT_GT(n, 20u);
  auto write = [&](const fs::path& to, const cv::Mat& image, const PhotoTags& tags) {
    std::vector<unsigned char> plain;
    cv::imencode(".jpg", image, plain, {cv::IMWRITE_JPEG_QUALITY, 92});
    const std::vector<unsigned char> tagged = WithExif(plain, tags);
    testing_util::WriteFile(to, std::string(tagged.begin(), tagged.end()));
  };
  double first_alt = 0;
  for (size_t k = 0; k < n; ++k) {
    std::string why;
    PhotoTags tags = *ReadPhotoTags(by_time[k].second, &why);
    tags.has_heading = false;
    if (k == 0) first_alt = tags.alt_m;
    tags.alt_m += 100.0 * k / (n - 1);
    write(dir / by_time[k].second.filename(), cv::imread(by_time[k].second.string()), tags);
  }
  // The climb: the first photo's view from half its height, before it.
  std::string why;
  PhotoTags climb = *ReadPhotoTags(by_time[0].second, &why);
  climb.has_heading = false;
  const cv::Mat full = cv::imread(by_time[0].second.string());
  const cv::Rect centre(full.cols / 4, full.rows / 4, full.cols / 2, full.rows / 2);
  cv::Mat closer;
  cv::resize(full(centre), closer, full.size(), 0, 0, cv::INTER_CUBIC);
  for (int c = 0; c < 2; ++c) {
    PhotoTags t = climb;
    t.date_time = "0000:00:00 00:00:0" + std::to_string(c);  // before the survey
    t.alt_m = first_alt - (c == 0 ? 30.0 : 25.0);  // 25-30 m below the survey's height
    write(dir / ("AAA_climb_" + std::to_string(c) + ".jpg"), closer, t);
  }
  const fs::path out = testing_util::FreshDir("drifting_out");
  auto r = RunFleetmap({"mosaic", "--images", dir.string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string said = r.out + r.err;
  EXPECT_NE(said.find("AAA_climb_0.jpg: taken"), std::string::npos) << said;
  EXPECT_NE(said.find("AAA_climb_1.jpg: taken"), std::string::npos) << said;
  EXPECT_NE(said.find("altitudes drift by"), std::string::npos) << said;
  std::ifstream in(out / "map" / "quality.json");
  const nlohmann::json q = nlohmann::json::parse(in);
  EXPECT_EQ(q["photos_left_out"].get<int>(), 2);
  EXPECT_EQ(q["photos_registered"].get<int>(), static_cast<int>(n));
  EXPECT_NEAR(q["altitude_drift_m"].get<double>(), 100.0, 20.0);
  EXPECT_LT(q["seam_misalignment_px"]["rms"].get<double>(), 0.5);
}

// The synthetic camera loses 25 % of its brightness at the corners
// (imaging.vignetting). The fit over the overlaps finds it, and removing it
// lowers the brightness step across the seams: 4.93 DN on this run without
// the correction (mosaic.vignetting_correction: false), 3.70 with it.
TEST_F(MosaicRun, TheVignettingIsFoundFromTheOverlapsAndRemoved) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const nlohmann::json q = Quality();
  // And the fleet's altitude layers, interleaved in time, are no drift:
  // the mission's own altitudes are as measured.
  EXPECT_EQ(q["altitude_drift_m"].get<double>(), 0.0);
  EXPECT_EQ((result_->out + result_->err).find("drift"), std::string::npos) << result_->out;
  ASSERT_EQ(q["vignetting_corner"].size(), 1u) << q["vignetting_corner"];
  EXPECT_NEAR(q["vignetting_corner"][0].get<double>(), 0.75, 0.03);
  EXPECT_LT(q["seam_brightness_step_dn"].get<double>(), 4.3);
}

// --images has no mission file for the map's options: --gsd-m and
// --max-features give them, range-checked.
TEST_F(MosaicRun, ImagesTakeTheMapResolutionAndFeatureCountFromTheCommandLine) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path out = testing_util::FreshDir("images_options");
  auto r = RunFleetmap({"mosaic", "--images", (*out_ / "images").string(), "-o", out.string(),
                        "--gsd-m", "0.25", "--max-features", "1500"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "map" / "quality.json");
  const nlohmann::json q = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(q["gsd_m"].get<double>(), 0.25);
  EXPECT_EQ(q["components"], 1);
  auto bad = RunFleetmap({"mosaic", "--images", (*out_ / "images").string(), "-o", out.string(),
                          "--gsd-m", "20"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--gsd-m: gsd_m must be a number in [0.001, 10] or auto, got 20"),
            std::string::npos)
      << bad.err;
}

// Key-by-key comparison of two summaries. The version and the mission
// file's digest are skipped; planning, flight and capture are deterministic
// C++ and must agree to `tight`; the mosaic depends on OpenCV's
// CPU-dispatched kernels, so its numbers may move by `loose` (relative, and
// for counts below 20, by loose x 20: 16 refitted pairs may be 19).
void ExpectSameSummary(const nlohmann::json& want, const nlohmann::json& got,
                       const std::string& path, double tight, double loose) {
  const std::string key = path.substr(path.rfind('/') + 1);
  if (key == "fleetmap_version" || key == "mission_digest") return;
  const double tol = path.rfind("/mosaic", 0) == 0 ? loose : tight;
  const bool exact = tol < loose;  // same lengths, same strings
  if (want.is_object()) {
    ASSERT_TRUE(got.is_object()) << path;
    for (auto it = want.begin(); it != want.end(); ++it) {
      ASSERT_TRUE(got.contains(it.key())) << path << "/" << it.key() << " is missing";
      ExpectSameSummary(*it, got[it.key()], path + "/" + it.key(), tight, loose);
    }
  } else if (want.is_array()) {
    ASSERT_TRUE(got.is_array()) << path;
    if (exact) {
      ASSERT_EQ(want.size(), got.size()) << path;
    }
    for (size_t i = 0; i < std::min(want.size(), got.size()); ++i) {
      ExpectSameSummary(want[i], got[i], path + "[" + std::to_string(i) + "]", tight, loose);
    }
  } else if (want.is_number()) {
    ASSERT_TRUE(got.is_number()) << path;
    const double a = want.get<double>(), b = got.get<double>();
    EXPECT_NEAR(b, a, tol * std::max(exact ? 1.0 : 20.0, std::fabs(a))) << path;
  } else if (exact) {
    EXPECT_EQ(want, got) << path;
  }
}

TEST_F(MosaicRun, SummaryMatchesTheGoldenFile) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  std::ifstream in(*out_ / "summary.json");
  const nlohmann::json got = nlohmann::json::parse(in);
  const std::string golden = testing_util::SourcePath("tests/golden/belmonte_small.summary.json");
  if (std::getenv("FLEETMAP_REGENERATE_GOLDEN")) {
    std::ofstream(golden) << got.dump(2) << "\n";
  }
  std::ifstream g(golden);
  ASSERT_TRUE(g.good()) << golden;
  const nlohmann::json want = nlohmann::json::parse(g);
  // 1e-9 holds across compilers too (GCC Release, clang sanitizer build):
  // random draws are never two arguments of one call, whose order of
  // evaluation would be the compiler's.
  const double tight = 1e-9;
  for (const char* section : {"mission", "planning", "flight", "imaging", "mosaic"}) {
    ASSERT_TRUE(want.contains(section)) << section;
    ExpectSameSummary(want[section], got[section], std::string("/") + section, tight, 0.15);
  }
}

TEST_F(MosaicRun, TheReportOpensInChromiumWithoutConsoleErrors) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path html = *out_ / "report" / "index.html";
  ASSERT_TRUE(fs::exists(html));
  const std::string page = testing_util::ReadFile(html);
  // Self-contained: Leaflet and Chart.js are inlined, nothing is fetched.
  EXPECT_NE(page.find("L.map("), std::string::npos);
  EXPECT_EQ(page.find("<script src="), std::string::npos);
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
  // Each vehicle's geofence, from its .plan.
  EXPECT_NE(page.find("\"inclusion\":true"), std::string::npos);
  // Every polygon the page draws is right-handed (RFC 7946 §3.1.6).
  const nlohmann::json data = testing_util::ReportPageData(page);
  EXPECT_GE(testing_util::ExpectRightHanded(data["fences"], "the report's fences"), 3);
  EXPECT_GE(testing_util::ExpectRightHanded(data["footprints"], "the report's footprints"), 50);
  EXPECT_GE(testing_util::ExpectRightHanded(data["partition"], "the report's partition"), 3);
  for (const char* table : {"Tables II and VI", "Tables VII and VIII", "Table A.1"}) {
    EXPECT_NE(page.find(table), std::string::npos) << table;
  }
  const fs::path shot =
      testing_util::ExpectOpensInChromium(html, testing_util::FreshDir("chromium"));
  EXPECT_GT(fs::file_size(shot), 50000u);
  // And the tables, as CSV.
  for (const char* csv : {"partition.csv", "paths.csv", "flight_metrics.csv", "mosaic_quality.csv",
                          "timing.csv"}) {
    const std::string text = testing_util::ReadFile(*out_ / "report" / csv);
    EXPECT_GE(std::count(text.begin(), text.end(), '\n'), 4) << csv << "\n" << text;
  }
  EXPECT_NE(testing_util::ReadFile(*out_ / "report" / "mosaic_quality.csv").find("checkpoints.rms,"),
            std::string::npos);
}

// The report on a tablet in the field, 390 px wide: the page itself never
// scrolls sideways (tables scroll in their own boxes), the map fills the
// width, the charts go to one column as wide as the screen. And printed
// to PDF: readable pages with the map and every table. Before, the page
// had no viewport, the charts stayed two to a row and the tables pushed
// the page wider than the screen.
TEST_F(MosaicRun, TheReportFitsAPhoneAndPrintsToPdf) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path dir = testing_util::FreshDir("report_phone");
  // A copy of the page that says, once drawn, how it is laid out.
  std::string page = testing_util::ReadFile(*out_ / "report" / "index.html");
  const std::string probe = R"(<script>window.addEventListener('load', () => setTimeout(() => {
  const de = document.documentElement, r = (e) => e.getBoundingClientRect();
  console.log('layout ' + JSON.stringify({scroll: de.scrollWidth, width: de.clientWidth,
    map: r(document.getElementById('map')).width,
    charts: [...document.querySelectorAll('canvas')].map((c) => Math.round(r(c).width)),
    tables: [...document.querySelectorAll('table')].map((t) => Math.round(r(t).right))}));
}, 300));</script>)";
  page.insert(page.rfind("</body>"), probe);
  testing_util::WriteFile(dir / "index.html", page);
  // Headless Chromium's window is at least 500 px wide: the phone is a
  // 390 px frame.
  const fs::path phone = testing_util::WriteFile(
      dir / "phone.html", "<!DOCTYPE html><html><body style=\"margin:0\"><iframe src=\"index.html\" "
                          "style=\"width:390px;height:2400px;border:0\"></iframe></body></html>");
  testing_util::RunChromium(phone, "--window-size=600,2400 --screenshot=" + (dir / "phone.png").string(),
                            dir / "chromium.log");
  nlohmann::json layout;
  for (const std::string& m : testing_util::ConsoleMessages(dir / "chromium.log")) {
    if (m.rfind("layout ", 0) == 0) layout = nlohmann::json::parse(m.substr(7));
  }
  ASSERT_TRUE(layout.is_object()) << testing_util::ReadFile(dir / "chromium.log");
  const double width = layout["width"].get<double>();
  EXPECT_GE(width, 370) << "390 px less a scroll bar";
  EXPECT_LE(width, 390);
  EXPECT_LE(layout["scroll"].get<double>(), width) << layout.dump() << ": the page scrolls sideways";
  EXPECT_GE(layout["map"].get<double>(), 0.9 * width) << layout.dump();
  ASSERT_EQ(layout["charts"].size(), 5u) << layout.dump();
  for (const auto& c : layout["charts"]) {
    EXPECT_GE(c.get<double>(), 0.8 * width) << layout.dump() << ": charts two to a row";
    EXPECT_LE(c.get<double>(), width) << layout.dump();
  }
  for (const auto& t : layout["tables"]) EXPECT_LE(t.get<double>(), width) << layout.dump();

  const fs::path pdf = dir / "report.pdf";
  const int pages = testing_util::PrintToPdf(*out_ / "report" / "index.html", pdf);
  EXPECT_GE(pages, 3) << "the map, the tables and the charts";
  EXPECT_LE(pages, 12);
  EXPECT_GT(fs::file_size(pdf), 100000u) << "the map and the charts are pictures";
}

// OUT as OpenDroneMap loads a project (ODM's stages/dataset.py and
// opendm/types.py, opendm/gcp.py, opendm/geo.py): every file in images/
// with an extension ODM reads is taken as a photo; gcp_list.txt and geo.txt
// are looked for in the project's top folder only (io.find); their first
// line is a CRS ODM parses ("EPSG:<code>"); a GCP line has at least 6
// fields, a geo line at least 3 (9 with yaw, pitch, roll and accuracies).
// Before, images/ held truth.tif (ODM would load it as a photo) and
// gcp_list.txt, where ODM does not look for it.
TEST_F(MosaicRun, TheOutputFolderIsAnOpenDroneMapProject) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::set<std::string> odm_reads = {".jpg", ".jpeg", ".png", ".tif", ".tiff",
                                           ".bmp", ".raw",  ".dng", ".nef", ".jxl"};
  std::set<std::string> photos;
  for (const auto& e : fs::directory_iterator(*out_ / "images")) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    EXPECT_TRUE(odm_reads.count(ext)) << e.path().filename() << " is not a photo";
    EXPECT_EQ(ext, ".jpg") << e.path().filename() << ": ODM would load it as a photo";
    photos.insert(e.path().filename().string());
  }
  EXPECT_GT(photos.size(), 50u);
  auto lines_of = [](const fs::path& f) {
    std::vector<std::vector<std::string>> lines;
    std::istringstream in(testing_util::ReadFile(f));
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      lines.push_back({});
      for (std::string w; words >> w;) lines.back().push_back(w);
    }
    return lines;
  };
  const auto gcp = lines_of(*out_ / "gcp_list.txt");
  ASSERT_GT(gcp.size(), 5u);
  EXPECT_EQ(gcp[0], (std::vector<std::string>{"EPSG:32630"}));
  for (size_t i = 1; i < gcp.size(); ++i) {
    ASSERT_GE(gcp[i].size(), 6u) << "gcp_list.txt:" << i + 1;
    EXPECT_TRUE(photos.count(gcp[i][5])) << "gcp_list.txt:" << i + 1 << ": " << gcp[i][5];
  }
  const auto geo = lines_of(*out_ / "geo.txt");
  EXPECT_EQ(geo[0], (std::vector<std::string>{"EPSG:4326"}));
  std::set<std::string> tagged;
  for (size_t i = 1; i < geo.size(); ++i) {
    ASSERT_EQ(geo[i].size(), 9u) << "geo.txt:" << i + 1;
    tagged.insert(geo[i][0]);
    EXPECT_NEAR(std::stod(geo[i][1]), -3.48, 0.01) << "longitude first";
    EXPECT_NEAR(std::stod(geo[i][2]), 40.19, 0.01);
    EXPECT_NEAR(std::stod(geo[i][5]), 0.0, 15.0) << "pitch 0 is a level, nadir camera";
  }
  EXPECT_EQ(tagged, photos);
  EXPECT_TRUE(fs::exists(*out_ / "truth" / "truth.tif"));
  // `mosaic --images OUT/images` reads geo.txt and gcp_list.txt beside the
  // folder, as ODM does.
  const fs::path again = testing_util::FreshDir("odm_project_images");
  const auto r = RunFleetmap({"mosaic", "--images", (*out_ / "images").string(), "-o",
                              (again / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json q = nlohmann::json::parse(testing_util::ReadFile(again / "out" / "map" / "quality.json"));
  EXPECT_GT(q["gcp_observations"].get<int>(), 0) << q.dump(1);
}

TEST_F(MosaicRun, RunFromAStageKeepsWhatCameBefore) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path photo = *out_ / "images" / "av1_001.jpg";
  const auto before = fs::last_write_time(photo);
  const std::string mission = testing_util::SourcePath("tests/data/belmonte_small.yaml");
  auto r = RunFleetmap({"run", mission, "-o", out_->string(), "--from", "mosaic"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(photo), before);  // the photos were not made again
  EXPECT_EQ(r.out.find("capture:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("report:"), std::string::npos) << r.out;
  auto only = RunFleetmap({"run", mission, "-o", out_->string(), "--only", "report"});
  ASSERT_EQ(only.exit_code, 0) << only.err;
  EXPECT_EQ(only.out.find("mosaic:"), std::string::npos) << only.out;
  EXPECT_EQ(Quality()["components"], 1);
  // A folder without the earlier stages' outputs is refused, by name.
  const fs::path empty = testing_util::FreshDir("from_nothing");
  auto refused = RunFleetmap({"run", mission, "-o", empty.string(), "--from", "capture"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("plan: missing: the plan stage did not complete in this folder for "
                            "this mission file; resume from it (--from plan)"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(empty / "images"));
}

// Also the determinism check: the rerun, in another folder, gives the same
// bytes as the shared run in summary.json, every photo and the map.
TEST_F(MosaicRun, AnInterruptedRunLeavesNothingThatLooksCompleteAndARerunGivesTheSameBytes) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path out = testing_util::FreshDir("interrupted");
  const std::string mission = testing_util::SourcePath("tests/data/belmonte_small.yaml");
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execl(FLEETMAP_BINARY, FLEETMAP_BINARY, "run", mission.c_str(), "-o", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  // Kill it while it writes the photos: wait for the fifth photo for as
  // long as the run lasts (minutes under the sanitizers), not a fixed time.
  bool caught = false, ended = false;
  int status = 0;
  while (!caught && !ended) {
    caught = fs::exists(out / ".images.partial" / "av1_005.jpg");
    ended = !caught && waitpid(pid, &status, WNOHANG) == pid;
    if (!caught && !ended) usleep(2000);
  }
  if (!ended) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(caught) << "the run finished or failed before it could be interrupted";
  EXPECT_FALSE(fs::exists(out / "images"));
  EXPECT_FALSE(fs::exists(out / "map"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  // A rerun cleans the partial folder up and completes.
  auto r = RunFleetmap({"run", mission, "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / ".images.partial"));
  EXPECT_TRUE(fs::exists(out / "map" / "mosaic.tif"));
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  int compared = 0;
  for (const auto& e : fs::directory_iterator(*out_ / "images")) {
    const fs::path other = out / "images" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(testing_util::ReadFile(e.path()) == testing_util::ReadFile(other)) << other;
    ++compared;
  }
  EXPECT_GT(compared, 50);
  for (const char* file : {"summary.json", "map/quality.json", "map/mosaic.tif",
                           "plan/waypoints.csv", "flight/metrics.csv"}) {
    EXPECT_TRUE(testing_util::ReadFile(*out_ / file) == testing_util::ReadFile(out / file)) << file;
  }
}

// A disk that fills up while the map is written: a 2 MiB tmpfs as root (CI
// runs as root), else a 2 MiB file size limit. One clear error, exit 3,
// and neither map/ nor summary.json left behind.
TEST_F(MosaicRun, ADiskThatFillsUpWhileTheMapIsWrittenIsAClearError) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path out = testing_util::FreshDir("full_disk");
  bool mounted = false;
  struct rlimit old_limit {};
  if (::geteuid() == 0) {
    mounted = ::mount("tmpfs", out.c_str(), "tmpfs", 0, "size=2m") == 0;
    ASSERT_TRUE(mounted) << "as root, mounting a 2 MiB tmpfs failed: " << std::strerror(errno);
  } else {
    ::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &old_limit);
    struct rlimit small = old_limit;
    small.rlim_cur = 2 << 20;
    ::setrlimit(RLIMIT_FSIZE, &small);
  }
  auto r = RunFleetmap({"mosaic", "--images", (*out_ / "images").string(), "-o", out.string()});
  const std::vector<std::string> left = testing_util::LeftBehind(out);
  if (mounted) {
    ::umount(out.c_str());
  } else {
    ::setrlimit(RLIMIT_FSIZE, &old_limit);
  }
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("error: io: " + out.string() + "/.map.partial/", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(mounted ? "the disk is full" : "cannot write"), std::string::npos) << r.err;
  EXPECT_TRUE(left.empty()) << "left behind: " << ::testing::PrintToString(left);
}

TEST(Mosaic, FewerThanTwoUsablePhotosIsAClearError) {
  const fs::path dir = testing_util::FreshDir("one_photo");
  testing_util::WriteFile(dir / "broken.jpg", "not an image");
  const fs::path out = testing_util::FreshDir("one_photo_out");
  auto r = RunFleetmap({"mosaic", "--images", dir.string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("0 usable photo(s) of 1 image file(s); fleetmap needs at least 2 to place them"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("broken.jpg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "map"));
  auto none = RunFleetmap({"mosaic", "--images", (dir / "nowhere").string(), "-o", out.string()});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("not a folder of photos"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace fleetmap::imaging
