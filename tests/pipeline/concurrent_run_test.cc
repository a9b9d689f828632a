// Two runs into one output folder, as two shells would start them: the
// real binary in the background, and a second run while it works (issue
// 36). Before the folder's lock, both ran and mixed their stages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/output_lock.h"
#include "tests/support/binary_run.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using testing_util::ComparableOutputs;
using testing_util::StartFleetmap;

TEST(ConcurrentRuns, TheSecondIsRefusedAtOnceAndTheFirstCompletesAsIfAlone) {
  const fs::path dir = testing_util::FreshDir("concurrent");
  const fs::path a = testing_util::WriteFile(dir / "a.yaml", testing_util::HighSmallSquare());
  const fs::path b = testing_util::WriteFile(
      dir / "b.yaml", testing_util::Replace(testing_util::HighSmallSquare(), "altitude_m: 40", "altitude_m: 45"));
  const fs::path out = dir / "out";
  const pid_t first = StartFleetmap({"run", a.string(), "-o", out.string()}, dir / "first.log");
  ASSERT_GT(first, 0);
  // The first holds the folder once its lock file names it.
  const std::string holder = "pid " + std::to_string(first) + ", ";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (testing_util::ReadFile(out / kLockFile).find(holder) == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const testing_util::CliResult second = testing_util::RunFleetmap({"run", b.string(), "-o", out.string()});
  int status = 0;
  const bool first_still_running = waitpid(first, &status, WNOHANG) == 0;
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_NE(second.err.find(out.string() + ": another fleetmap run is writing into this folder (" + holder),
            std::string::npos)
      << second.err;
  if (first_still_running) {
    ASSERT_EQ(waitpid(first, &status, 0), first);
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << testing_util::ReadFile(dir / "first.log");
  // As if it had run alone: the same files, byte for byte.
  const testing_util::CliResult lone = testing_util::RunFleetmap({"run", a.string(), "-o", (dir / "lone").string()});
  ASSERT_EQ(lone.exit_code, 0) << lone.err;
  const std::vector<std::string> files = ComparableOutputs(dir / "lone");
  EXPECT_EQ(ComparableOutputs(out), files);
  for (const std::string& f : files) {
    EXPECT_EQ(testing_util::ReadFile(out / f), testing_util::ReadFile(dir / "lone" / f)) << f;
  }
}

}  // namespace
}  // namespace fleetmap::pipeline
