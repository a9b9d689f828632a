// The one stage table (issue 34): the CLI, the runner, the staleness checks
// and the workflow read it.
#include "pipeline/stage_table.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <set>
#include <sstream>

#include "pipeline/config/config.h"
#include "pipeline/output_root.h"
#include "pipeline/run_stages.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

TEST(StageTable, TheStagesRunInTheirEnumsOrderAndWriteDistinctEntries) {
  std::set<std::string> entries;
  for (size_t i = 0; i < Stages().size(); ++i) {
    const StageSpec& s = Stages()[i];
    EXPECT_EQ(static_cast<size_t>(s.stage), i) << s.name;
    EXPECT_EQ(&SpecOf(s.stage), &s);
    EXPECT_EQ(FindStage(s.name), &s);
    EXPECT_LE(static_cast<int>(s.needs), static_cast<int>(s.stage)) << s.name;
    ASSERT_FALSE(s.outputs.empty()) << s.name;
    for (const std::string& o : s.outputs) EXPECT_TRUE(entries.insert(o).second) << o;
  }
  EXPECT_EQ(FindStage("fly"), nullptr);
  EXPECT_EQ(StageNames(), (std::vector<std::string>{"plan", "simulate", "capture", "mosaic",
                                                    "report"}));
}

TEST(StageTable, TheListingIsALineAStageWithItsOutputs) {
  EXPECT_EQ(StageListing(),
            "plan\tplan\nsimulate\tflight\ncapture\timages\ttruth\tgcp_list.txt\tgeo.txt\n"
            "mosaic\tmap\nreport\treport\n");
  const auto r = testing_util::RunFleetmap({"--list-stages"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, StageListing());
}

// The capture's `imaging.threads` set OpenCV's thread count for the rest of
// the process, the mosaic's too (issue 34).
TEST(StageTable, TheCapturesThreadCountDoesNotCarryIntoTheNextStage) {
  const auto dir = testing_util::FreshDir("stage_threads");
  // Small photos, so that rendering them on one thread is quick.
  const std::string yaml =
      testing_util::Replace(testing_util::SmallSquare(), "    platform: hummingbird\n",
                            "    platform: hummingbird\n    camera: small\n") +
      "cameras:\n  small: {resolution_px: [160, 120]}\n"
      "imaging: {threads: 1, truth_gsd_m: 0.2, write_truth: false}\n";
  const Config config = LoadConfig(testing_util::WriteFile(dir / "mission.yaml", yaml));
  const int before = cv::getNumThreads();
  ASSERT_NE(before, 1) << "the test needs OpenCV on more than one thread";
  const OutputLock lock = ClaimOutputFolder(dir / "out", config.inputs);
  std::ostringstream log;
  RunStages(config, Stage::kPlan, Stage::kCapture, dir / "out", log);
  EXPECT_EQ(cv::getNumThreads(), before);
}

}  // namespace
}  // namespace fleetmap::pipeline
