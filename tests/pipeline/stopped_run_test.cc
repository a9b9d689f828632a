// Runs that are stopped (issue 36, class 2): killed at each stage, then
// resumed with --from that stage, the folder ends as an uninterrupted run
// leaves it; SIGTERM ends a run at once with "interrupted at STAGE", exit
// 143, and the log of what it did. Before, a killed run could not resume
// ("summary.json: missing... run every stage") and a terminated one left a
// 0-byte log.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/stage_table.h"
#include "tests/support/binary_run.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using testing_util::ComparableOutputs;
using testing_util::HighSmallSquare;
using testing_util::ReadFile;
using testing_util::RunFleetmap;
using testing_util::StartFleetmap;

// Waits until the run `pid` is writing `stage` (its partial folder is
// there), then sends `signal` (0: none, only the wait). Whether the signal came while it ran: a
// stage of milliseconds (the plan) may be over before it is seen.
bool SignalDuring(pid_t pid, const fs::path& out, const StageSpec& stage, int signal) {
  const fs::path partial = out / ("." + stage.outputs.front() + ".partial");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  int status = 0;
  while (!fs::exists(partial)) {
    if (waitpid(pid, &status, WNOHANG) == pid || std::chrono::steady_clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return kill(pid, signal) == 0;
}

// A run of HighSmallSquare() into `dir`/out, in the background, with `act`
// done to it (and its OUT) once it writes the capture, then waited for.
struct StoppedRun {
  fs::path dir, out;
  std::string mission;
  bool acted = false;  ///< the capture was seen, and `act` done
  int status = 0;      ///< waitpid's
};

StoppedRun StopDuringCapture(const std::string& name, const std::function<void(pid_t, const fs::path& out)>& act) {
  StoppedRun r;
  r.dir = testing_util::FreshDir(name);
  r.mission = testing_util::WriteFile(r.dir / "m.yaml", HighSmallSquare()).string();
  r.out = r.dir / "out";
  const pid_t pid = StartFleetmap({"run", r.mission, "-o", r.out.string()}, r.dir / "run.log");
  r.acted = SignalDuring(pid, r.out, SpecOf(Stage::kCapture), 0);  // signal 0: only the wait
  if (r.acted) act(pid, r.out);
  waitpid(pid, &r.status, 0);
  return r;
}

// The folder `out` holds what `lone` holds, byte for byte.
void ExpectSameOutputs(const fs::path& out, const fs::path& lone, const std::string& what) {
  const std::vector<std::string> files = ComparableOutputs(lone);
  EXPECT_EQ(ComparableOutputs(out), files) << what;
  for (const std::string& f : files) {
    EXPECT_EQ(ReadFile(out / f), ReadFile(lone / f)) << what << ": " << f;
  }
}

TEST(StoppedRuns, AKilledRunResumesFromTheStageItWasInAndEndsAsAnUninterruptedOne) {
  const fs::path dir = testing_util::FreshDir("killed");
  const std::string mission = testing_util::WriteFile(dir / "m.yaml", HighSmallSquare()).string();
  const testing_util::CliResult lone = RunFleetmap({"run", mission, "-o", (dir / "lone").string()});
  ASSERT_EQ(lone.exit_code, 0) << lone.err;
  int killed_during = 0;
  for (const StageSpec& stage : Stages()) {
    const fs::path out = dir / ("out_" + stage.name);
    const pid_t pid = StartFleetmap({"run", mission, "-o", out.string()}, dir / (stage.name + ".log"));
    ASSERT_GT(pid, 0);
    const bool sent = SignalDuring(pid, out, stage, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!sent || !WIFSIGNALED(status)) continue;
    ++killed_during;
    std::cout << "killed during " << stage.name << "\n";
    const testing_util::CliResult resumed =
        RunFleetmap({"run", mission, "-o", out.string(), "--from", stage.name});
    ASSERT_EQ(resumed.exit_code, 0) << stage.name << ": " << resumed.err;
    ExpectSameOutputs(out, dir / "lone", "killed at " + stage.name);
  }
  // The plan and the report may end before their folder is seen; the
  // simulation, the capture and the mosaic take long enough to be killed.
  EXPECT_GE(killed_during, 3);
}

TEST(StoppedRuns, ALaterStageCannotResumeBeforeTheStageThatWasKilled) {
  const StoppedRun r =
      StopDuringCapture("killed_capture", [](pid_t pid, const fs::path&) { kill(pid, SIGKILL); });
  ASSERT_TRUE(r.acted);
  const fs::path& out = r.out;
  const std::string& mission = r.mission;
  const testing_util::CliResult later = RunFleetmap({"run", mission, "-o", out.string(), "--from", "mosaic"});
  EXPECT_EQ(later.exit_code, 2);
  EXPECT_NE(later.err.find((out / "images").string() + ": missing: the capture stage did not complete in this "
                           "folder for this mission file; resume from it (--from capture)"),
            std::string::npos)
      << later.err;
}

TEST(StoppedRuns, SigtermSaysWhereTheRunStoppedAndKeepsItsLog) {
  const StoppedRun r =
      StopDuringCapture("terminated", [](pid_t pid, const fs::path&) { kill(pid, SIGTERM); });
  ASSERT_TRUE(r.acted);
  const fs::path& dir = r.dir;
  const fs::path& out = r.out;
  const std::string& mission = r.mission;
  ASSERT_TRUE(WIFEXITED(r.status));
  EXPECT_EQ(WEXITSTATUS(r.status), 143);
  const std::string log = ReadFile(dir / "run.log");
  EXPECT_NE(log.find("simulation: "), std::string::npos) << log;
  EXPECT_NE(log.find("error: interrupted at capture; what came before it is complete: resume with "
                     "fleetmap run "),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const testing_util::CliResult resumed = RunFleetmap({"run", mission, "-o", out.string(), "--from", "capture"});
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(out / ".images.partial"));
}

// `rm -rf OUT` 4 s into a run ended with exit 0 and "outputs in out" while
// plan/ and flight/ were gone: the later stages made OUT again.
TEST(StoppedRuns, FoldersRemovedUnderARunFailItInsteadOfEndingComplete) {
  // What the stage being written needs is gone with OUT too (it then fails
  // writing it); the folders that are done are what the end must notice.
  const StoppedRun r = StopDuringCapture("removed", [](pid_t, const fs::path& out) {
    fs::remove_all(out / "plan");
    fs::remove_all(out / "flight");
  });
  ASSERT_TRUE(r.acted);
  const fs::path& dir = r.dir;
  const fs::path& out = r.out;
  ASSERT_TRUE(WIFEXITED(r.status));
  EXPECT_EQ(WEXITSTATUS(r.status), 3);
  const std::string log = ReadFile(dir / "run.log");
  EXPECT_NE(log.find((out / "plan").string() + ": removed or changed while this run was writing "
                     "into " + out.string()),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("outputs in"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

}  // namespace
}  // namespace fleetmap::pipeline
