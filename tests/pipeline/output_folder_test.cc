// Every command, given an output folder that holds a user's files, an input,
// or another mission's outputs (issue 14): refused before any work, with
// every file left as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using testing_util::FreshDir;
using testing_util::kValid;
using testing_util::ReadFile;
using testing_util::Replace;
using testing_util::RunFleetmap;
using testing_util::WriteFile;

// A project folder as a user keeps one: their photos, their report, notes.
std::map<fs::path, std::string> UserFiles(const fs::path& dir) {
  const std::map<std::string, std::string> files = {
      {"images/DJI_0001.JPG", "\xff\xd8\xff\xe0 a photo"},
      {"report/final.docx", "the agronomist's report"},
      {"plan/field.plan", "{\"hand\": \"made\"}"},
      {"map/mosaic.tif", "their own map"},
      {"notes.txt", "notes"},
  };
  std::map<fs::path, std::string> out;
  for (const auto& [rel, bytes] : files) {
    fs::create_directories((dir / rel).parent_path());
    WriteFile(dir / rel, bytes);
    out[dir / rel] = bytes;
  }
  return out;
}

testing::AssertionResult AllThere(const std::map<fs::path, std::string>& files) {
  for (const auto& [path, bytes] : files) {
    if (!fs::exists(path)) return testing::AssertionFailure() << path << " is gone";
    if (ReadFile(path) != bytes) return testing::AssertionFailure() << path << " was changed";
  }
  return testing::AssertionSuccess();
}

TEST(OutputFolder, EveryCommandOverAFolderOfUserFilesRefusesAndKeepsEveryFile) {
  const fs::path dir = FreshDir("user");
  const fs::path mission = WriteFile(dir / "mission.yaml", kValid);
  const fs::path project = dir / "project";
  const auto files = UserFiles(project);
  const fs::path photos = dir / "photos";
  fs::create_directories(photos);
  const std::vector<std::vector<std::string>> commands = {
      {"plan", mission.string()},    {"simulate", mission.string()},
      {"capture", mission.string()}, {"mosaic", mission.string()},
      {"report", mission.string()},  {"run", mission.string()},
      {"mosaic", "--images", photos.string()}};
  for (std::vector<std::string> c : commands) {
    c.push_back("-o");
    c.push_back(project.string());
    const auto r = RunFleetmap(c);
    EXPECT_EQ(r.exit_code, 2) << c[0] << ": " << r.err;
    EXPECT_NE(r.err.find(project.string() + ": is not empty and fleetmap did not make it (it "
                                            "holds 'images'"),
              std::string::npos)
        << c[0] << ": " << r.err;
    EXPECT_EQ(r.out.find("negotiation:"), std::string::npos) << "it planned first:\n" << r.out;
    EXPECT_TRUE(AllThere(files)) << c[0];
  }
}

TEST(OutputFolder, AnOutputFolderHoldingAnInputIsRefused) {
  const fs::path dir = FreshDir("inputs");
  const fs::path mission = WriteFile(dir / "mission.yaml", kValid);
  // plan X/plan/mission.yaml -o X once deleted the mission file.
  auto r = RunFleetmap({"plan", mission.string(), "-o", dir.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("holds the input " + mission.string()), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(mission), kValid);
  // mosaic --images X/map -o X once deleted its own photos.
  fs::create_directories(dir / "x" / "map");
  WriteFile(dir / "x" / "map" / "a.jpg", "photo");
  r = RunFleetmap({"mosaic", "--images", (dir / "x" / "map").string(), "-o", (dir / "x").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("holds the input " + (dir / "x" / "map").string()), std::string::npos)
      << r.err;
  EXPECT_EQ(ReadFile(dir / "x" / "map" / "a.jpg"), "photo");
  // The field file counts as an input too.
  const fs::path field_dir = dir / "f";
  fs::create_directories(field_dir / "data");
  WriteFile(field_dir / "data" / "field.geojson",
            R"({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
              "coordinates": [[[-3.4840, 40.1890], [-3.4800, 40.1890], [-3.4800, 40.1910],
              [-3.4840, 40.1910], [-3.4840, 40.1890]]]}})");
  const std::string yaml = Replace(Replace(kValid,
      "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
      "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n", "  file: data/field.geojson\n"),
      "  no_fly:\n    - name: well\n      boundary: [[40.1900, -3.4830], [40.1900, -3.4829], "
      "[40.1901, -3.4829]]\n", "");
  const fs::path m2 = WriteFile(field_dir / "m2.yaml", yaml);
  r = RunFleetmap({"plan", m2.string(), "-o", (field_dir / "data").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("holds the input " + (field_dir / "data" / "field.geojson").string()),
            std::string::npos) << r.err;
}

TEST(OutputFolder, AFileTheUserPutInAStageFolderIsKeptAndTheRerunRefused) {
  const fs::path dir = FreshDir("added");
  const fs::path mission = WriteFile(dir / "mission.yaml", kValid);
  const fs::path out = dir / "out";
  ASSERT_EQ(RunFleetmap({"plan", mission.string(), "-o", out.string()}).exit_code, 0);
  WriteFile(out / "plan" / "my_notes.txt", "mine");
  const auto r = RunFleetmap({"plan", mission.string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((out / "plan" / "my_notes.txt").string() + ": fleetmap did not write this"),
            std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(out / "plan" / "my_notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(out / "plan" / "a_sortie1.plan"));
  // Without it, the same command replaces its own folder.
  fs::remove(out / "plan" / "my_notes.txt");
  EXPECT_EQ(RunFleetmap({"plan", mission.string(), "-o", out.string()}).exit_code, 0);
}

TEST(OutputFolder, AReportOfAnotherMissionsOutputsIsRefused) {
  const fs::path dir = FreshDir("other");
  const fs::path a = WriteFile(dir / "a.yaml", kValid);
  const fs::path b = WriteFile(dir / "b.yaml", Replace(kValid, "altitude_m: 20", "altitude_m: 25"));
  const fs::path out = dir / "out";
  ASSERT_EQ(RunFleetmap({"plan", a.string(), "-o", out.string()}).exit_code, 0);
  auto r = RunFleetmap({"report", b.string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((out / "summary.json").string() + ": was made from another mission file"),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "report"));
  r = RunFleetmap({"run", b.string(), "--from", "simulate", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("made from another mission file"), std::string::npos) << r.err;
}

TEST(OutputFolder, AFailedRunLeavesNoSummaryAndMarksWhatItWouldHaveReplacedStale) {
  const fs::path dir = FreshDir("failed");
  const fs::path a = WriteFile(dir / "a.yaml", kValid);
  // C is valid, but its vehicle cannot reach the field: planning fails.
  const fs::path c = WriteFile(
      dir / "c.yaml", Replace(kValid, "position: [40.1889, -3.4841]", "position: [40.6889, -3.4841]"));
  const fs::path out = dir / "out";
  ASSERT_EQ(RunFleetmap({"plan", a.string(), "-o", out.string()}).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  const auto r = RunFleetmap({"run", c.string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "a failed run left a summary";
  EXPECT_TRUE(fs::exists(out / "plan" / "a_sortie1.plan"));  // A's plan, kept but stale
  const auto report = RunFleetmap({"report", a.string(), "-o", out.string()});
  EXPECT_EQ(report.exit_code, 2) << report.err;
  const auto mosaic_a = RunFleetmap({"run", a.string(), "--from", "simulate", "-o", out.string()});
  EXPECT_EQ(mosaic_a.exit_code, 2) << mosaic_a.err;
  // A whole run of A makes the folder A's again.
  EXPECT_EQ(RunFleetmap({"plan", a.string(), "-o", out.string()}).exit_code, 0);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

}  // namespace
}  // namespace fleetmap::pipeline
