#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "pipeline/output_lock.h"

#include "pipeline/cli.h"

namespace fleetmap::testing_util {

/// The directories FreshDir made for the running test.
inline std::vector<std::filesystem::path>& FreshDirs() {
  static std::vector<std::filesystem::path> dirs;
  return dirs;
}

/// Removes a passing test's fresh directories when it ends (a failing
/// test's stay, to be looked at).
class RemoveFreshDirs : public ::testing::EmptyTestEventListener {
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (!info.result()->Failed()) {
      std::error_code ec;
      for (const std::filesystem::path& d : FreshDirs()) std::filesystem::remove_all(d, ec);
    }
    FreshDirs().clear();
  }
};
inline const bool kRemoveFreshDirs = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new RemoveFreshDirs);
  return true;
}();

/// A fresh directory under the test temp dir, removed first if it exists,
/// and again when the test passes. Named after the running test and the
/// process, so that ctest -j can run tests side by side.
inline std::filesystem::path FreshDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test =
      info ? std::string(info->test_suite_name()) + "." + info->name() : "";
  const std::filesystem::path d =
      std::filesystem::path(::testing::TempDir()) /
      ("fleetmap_" + test + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  FreshDirs().push_back(d);
  return d;
}

inline std::filesystem::path WriteFile(const std::filesystem::path& path,
                                       const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string SourcePath(const std::string& relative) {
  return std::string(FLEETMAP_SOURCE_DIR) + "/" + relative;
}

/// The whole text of a file ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// What a failed run left in `out`, by name: everything but fleetmap's
/// record of the folder (.fleetmap.json) when it records nothing written,
/// and the folder's lock (pipeline::kLockFile).
inline std::vector<std::string> LeftBehind(const std::filesystem::path& out) {
  std::vector<std::string> left;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name == pipeline::kLockFile) continue;
    if (name == ".fleetmap.json") {
      const std::string text = ReadFile(e.path());
      if (text.find("\"entries\": {}") != std::string::npos) continue;
    }
    left.push_back(name);
  }
  return left;
}

/// Result of running the CLI in-process.
struct CliResult {
  int exit_code;
  std::string out;
  std::string err;
};

inline CliResult RunFleetmap(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"fleetmap"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = pipeline::RunCli(static_cast<int>(argv.size()), argv.data(),
                                    out, err);
  return {code, out.str(), err.str()};
}

}  // namespace fleetmap::testing_util
