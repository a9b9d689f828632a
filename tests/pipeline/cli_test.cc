#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/version.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

using testing_util::RunFleetmap;
using testing_util::SourcePath;

TEST(Cli, VersionAndHelp) {
  auto v = RunFleetmap({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find(kVersion), std::string::npos);
  auto h = RunFleetmap({"--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("validate"), std::string::npos);
}

TEST(Cli, ValidatePrintsTheBelmonteSummary) {
  auto r = RunFleetmap({"validate", SourcePath("datasets/belmonte/mission.yaml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("UTM zone 30N, EPSG:32630"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ha flyable"), std::string::npos);
  EXPECT_NE(r.out.find("hummingbird"), std::string::npos);
  EXPECT_NE(r.out.find("ar100"), std::string::npos);
  // av1 at 20 m with a 6.17 mm sensor and 4.5 mm lens: 27.4 x 20.2 m.
  EXPECT_NE(r.out.find("27.4 x 20.2"), std::string::npos) << r.out;
}

TEST(Cli, MissingMissionFileIsAnError) {
  auto r = RunFleetmap({"validate", "/nonexistent/mission.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/mission.yaml: the mission file cannot be read (No such file or directory)"),
            std::string::npos)
      << r.err;
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
  auto r = RunFleetmap({"fly"});
  EXPECT_EQ(r.exit_code, 1);
}

}  // namespace
}  // namespace fleetmap::pipeline

namespace fleetmap::pipeline {
namespace {

TEST(CliPlan, WritesThePartitionAndSummary) {
  const auto out = testing_util::FreshDir("plan");
  auto r = testing_util::RunFleetmap(
      {"plan", testing_util::SourcePath("datasets/belmonte/mission.yaml"), "-o",
       out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream geo(out / "plan" / "partition.geojson");
  ASSERT_TRUE(geo.good());
  const auto partition = nlohmann::json::parse(geo);
  ASSERT_EQ(partition["features"].size(), 3u);
  double share = 0.0;
  for (const auto& f : partition["features"]) {
    EXPECT_TRUE(f["properties"].contains("vehicle"));
    EXPECT_GT(f["properties"]["area_m2"].get<double>(), 0.0);
    share += f["properties"]["share"].get<double>();
  }
  EXPECT_NEAR(share, 1.0, 1e-4);
  std::ifstream sum(out / "summary.json");
  const auto summary = nlohmann::json::parse(sum);
  const auto& neg = summary["planning"]["negotiation"];
  for (const char* key : {"rounds", "messages", "bytes", "union_fraction"}) {
    EXPECT_TRUE(neg.contains(key)) << key;
  }
  // Wall-clock times are in timing.json, not in summary.json.
  EXPECT_FALSE(neg.contains("time_s"));
  std::ifstream tim(out / "timing.json");
  ASSERT_TRUE(tim.good());
  const auto timing = nlohmann::json::parse(tim);
  for (const char* key : {"time_s", "peak_memory_mb", "negotiation_s", "coverage_s"}) {
    EXPECT_TRUE(timing["plan"].contains(key)) << key;
  }
  EXPECT_EQ(summary["planning"]["vehicles"].size(), 3u);
  EXPECT_EQ(summary["mission"]["epsg"], 32630);
  EXPECT_FALSE(std::filesystem::exists(out / ".plan.partial"));
}

TEST(CliPlan, FleetThatCannotFlyItsShareIsAnErrorAndWritesNothing) {
  const auto dir = testing_util::FreshDir("smallfleet");
  std::string yaml = testing_util::ReadFile(testing_util::SourcePath("datasets/lamancha_large/mission.yaml"));
  // Keep only the first vehicle for 69 ha.
  const size_t first = yaml.find("  - {id: u2");
  const size_t grid = yaml.find("\ngrid:");
  yaml.erase(first, grid - first + 1);
  yaml = std::regex_replace(yaml, std::regex("field\\.kml"),
                            testing_util::SourcePath("datasets/lamancha_large/field.kml"));
  testing_util::WriteFile(dir / "mission.yaml", yaml);
  const auto out = dir / "out";
  auto r = testing_util::RunFleetmap({"plan", (dir / "mission.yaml").string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // By how much, from the plans: area and flight minutes, per vehicle.
  EXPECT_NE(r.err.find("the fleet cannot cover the field with the batteries it has: "),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" min of flight short"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(u1 lacks "), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "plan"));
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
}

TEST(CliSimulate, WritesFlightLogsMetricsAndSummary) {
  const auto out = testing_util::FreshDir("sim");
  auto r = testing_util::RunFleetmap(
      {"simulate", testing_util::SourcePath("datasets/belmonte/mission.yaml"), "-o",
       out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* v : {"av1", "av2", "av3"}) {
    std::ifstream csv(out / "flight" / (std::string(v) + ".csv"));
    ASSERT_TRUE(csv.good()) << v;
    std::string header;
    std::getline(csv, header);
    EXPECT_NE(header.find("time_s"), std::string::npos) << header;
    EXPECT_NE(header.find("lat_deg"), std::string::npos) << header;
    size_t rows = 0;
    for (std::string line; std::getline(csv, line);) ++rows;
    EXPECT_GT(rows, 1000u) << v;  // minutes of flight at 10 Hz
  }
  std::ifstream metrics(out / "flight" / "metrics.csv");
  ASSERT_TRUE(metrics.good());
  std::ifstream sum(out / "summary.json");
  const auto summary = nlohmann::json::parse(sum);
  const auto& flight = summary["flight"];
  ASSERT_EQ(flight["vehicles"].size(), 3u);
  for (const auto& v : flight["vehicles"]) {
    for (const char* key : {"id", "position_error_pct", "position_error_rmse_m",
                            "altitude_error_pct", "coverage_time_s", "path_length_m",
                            "battery_used_pct", "mission_time_s"}) {
      EXPECT_TRUE(v.contains(key)) << key;
    }
    EXPECT_LT(v["position_error_rmse_m"].get<double>(), 5.0);
    EXPECT_GT(v["path_length_m"].get<double>(), 100.0);
  }
  EXPECT_GT(flight["min_separation_m"].get<double>(), 5.0);
  EXPECT_TRUE(summary.contains("planning"));
  EXPECT_FALSE(std::filesystem::exists(out / ".flight.partial"));
}

TEST(CliSimulate, UnstableGainsAreAnErrorAndWriteNoFlightLogs) {
  const auto dir = testing_util::FreshDir("unstable");
  std::string yaml = testing_util::ReadFile(testing_util::SourcePath("datasets/belmonte/mission.yaml"));
  yaml += "  gains: {attitude_hz: 80}\n";  // beyond what the motors can follow
  testing_util::WriteFile(dir / "mission.yaml", yaml);
  const auto out = dir / "out";
  auto r = testing_util::RunFleetmap({"simulate", (dir / "mission.yaml").string(), "-o",
                                      out.string()});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "flight"));
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
}

// Issue 34: a fleet of one printed "closest approach 0.0 m ()" and wrote
// 0 m into the summary, an approach that never happened.
TEST(CliSimulate, AFleetOfOneHasNoClosestApproach) {
  const auto dir = testing_util::FreshDir("sim_one");
  testing_util::WriteFile(dir / "mission.yaml", testing_util::SmallSquare());
  auto r = testing_util::RunFleetmap(
      {"simulate", (dir / "mission.yaml").string(), "-o", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("closest approach: none, no two vehicles were in the air together"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("closest approach 0.0 m"), std::string::npos) << r.out;
  const auto summary = nlohmann::json::parse(testing_util::ReadFile(dir / "out" / "summary.json"));
  EXPECT_TRUE(summary["flight"]["min_separation_m"].is_null()) << summary["flight"];
  EXPECT_TRUE(summary["planning"]["min_separation_m"].is_null()) << summary["planning"];
  EXPECT_TRUE(summary["planning"]["min_separation_with_margin_m"].is_null());
}

TEST(CliCapture, WritesGeotaggedPhotosTheSidecarAndTheTruth) {
  const auto dir = testing_util::FreshDir("capture");
  // The paper's grid: its photos leave gaps, which capture warns about.
  const std::string source =
      testing_util::ReadFile(testing_util::SourcePath("datasets/belmonte/paper_grid.yaml"));
  // Small photos and a coarse truth keep the test quick; the plan is the
  // same (the footprint depends on the sensor and lens, not the pixels).
  std::string yaml = std::regex_replace(source, std::regex("resolution_px: \\[1280, 960\\]"),
                                        "resolution_px: [320, 240]");
  yaml += "\nimaging: {truth_gsd_m: 0.05}\n";
  testing_util::WriteFile(dir / "mission.yaml", yaml);
  const auto out = dir / "out";
  auto r = testing_util::RunFleetmap({"capture", (dir / "mission.yaml").string(), "-o",
                                      out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("av1: the photo footprint 27.4 x 20.2 m at 20 m is smaller than the grid "
                       "cell 32.7 x 19.5 m"),
            std::string::npos)
      << r.out;
  std::ifstream sum(out / "summary.json");
  const auto summary = nlohmann::json::parse(sum);
  int flown = 0;
  for (const auto& v : summary["flight"]["vehicles"]) flown += v["photos"].get<int>();
  EXPECT_GT(flown, 40);
  EXPECT_EQ(summary["imaging"]["photos"].get<int>(), flown);
  int jpgs = 0;
  for (const auto& e : std::filesystem::directory_iterator(out / "images")) {
    jpgs += e.path().extension() == ".jpg" ? 1 : 0;
  }
  EXPECT_EQ(jpgs, flown);
  std::ifstream csv(out / "truth" / "cameras.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, flown);
  // An OpenDroneMap project: the photos alone in images/, ODM's files beside
  // it, the ground truth in truth/.
  EXPECT_TRUE(std::filesystem::exists(out / "truth" / "truth.tif"));
  EXPECT_TRUE(std::filesystem::exists(out / "truth" / "markers.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "gcp_list.txt"));
  EXPECT_TRUE(std::filesystem::exists(out / "geo.txt"));
  EXPECT_FALSE(std::filesystem::exists(out / ".images.partial"));
}

TEST(CliReport, ReportWithoutEarlierStagesSaysWhatToRun) {
  const auto out = testing_util::FreshDir("report");
  auto r = testing_util::RunFleetmap(
      {"report", testing_util::SourcePath("datasets/belmonte/mission.yaml"), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("summary.json: missing; run fleetmap run"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "report"));
}

}  // namespace
}  // namespace fleetmap::pipeline
