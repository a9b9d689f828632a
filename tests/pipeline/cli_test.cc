#include <gtest/gtest.h>

#include "mission/version.h"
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
  EXPECT_NE(r.err.find("/nonexistent/mission.yaml: cannot open"), std::string::npos) << r.err;
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
  auto r = RunFleetmap({"fly"});
  EXPECT_EQ(r.exit_code, 1);
}

}  // namespace
}  // namespace fleetmap::pipeline
