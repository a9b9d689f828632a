// Two runs into one output folder, as two shells would start them: the
// real binary in the background, and a second run while it works (issue
// 36). Before the folder's lock, both ran and mixed their stages.
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fcntl.h>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/output_lock.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

extern char** environ;

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;

// `FLEETMAP_BINARY args...` in the background, its output into `log`.
pid_t Start(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {FLEETMAP_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// The files of a run's folder that do not carry times or the run's own
// name: what two runs of one mission make alike.
std::vector<std::string> Outputs(const fs::path& out) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name == "timing.json" || name == "timing.csv" ||
        name == "index.html" || name == ".fleetmap.json" || name == kLockFile) {
      continue;
    }
    files.push_back(fs::relative(e.path(), out).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ConcurrentRuns, TheSecondIsRefusedAtOnceAndTheFirstCompletesAsIfAlone) {
  const fs::path dir = testing_util::FreshDir("concurrent");
  const fs::path a = testing_util::WriteFile(dir / "a.yaml", testing_util::SmallSquare());
  const fs::path b = testing_util::WriteFile(
      dir / "b.yaml", testing_util::Replace(testing_util::SmallSquare(), "altitude_m: 20", "altitude_m: 25"));
  const fs::path out = dir / "out";
  const pid_t first = Start({"run", a.string(), "-o", out.string()}, dir / "first.log");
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
  const std::vector<std::string> files = Outputs(dir / "lone");
  EXPECT_EQ(Outputs(out), files);
  for (const std::string& f : files) {
    EXPECT_EQ(testing_util::ReadFile(out / f), testing_util::ReadFile(dir / "lone" / f)) << f;
  }
}

}  // namespace
}  // namespace fleetmap::pipeline
