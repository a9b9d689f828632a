#pragma once
// The real fleetmap binary started as a shell would start it, for tests of
// what happens between runs: two at once, one killed (issue 36).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/output_lock.h"

extern char** environ;

namespace fleetmap::testing_util {

/// `FLEETMAP_BINARY args...` in the background, its stdout and stderr into
/// `log`; its pid.
inline pid_t StartFleetmap(const std::vector<std::string>& args, const std::filesystem::path& log) {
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

/// The files of a run's folder that do not carry times or the run's own
/// record: what two runs of one mission make alike.
inline std::vector<std::string> ComparableOutputs(const std::filesystem::path& out) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name == "timing.json" || name == "timing.csv" ||
        name == "index.html" || name == ".fleetmap.json" || name == pipeline::kLockFile) {
      continue;
    }
    files.push_back(std::filesystem::relative(e.path(), out).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace fleetmap::testing_util
