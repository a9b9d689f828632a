#pragma once
// Opens a report in Debian's headless Chromium, as a user would.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "tests/test_util.h"

namespace fleetmap::testing_util {

/// Loads `html` in headless Chromium, takes a screenshot into `beside` (never
/// into OUT: fleetmap refuses to replace a report/ holding files it did not
/// write), and fails the test for each console message that is not the
/// page's own "fleetmap report ready", or when that comes other than once.
/// Returns the screenshot.
inline std::filesystem::path ExpectOpensInChromium(const std::filesystem::path& html,
                                                   const std::filesystem::path& beside) {
  const std::filesystem::path shot = beside / "screenshot.png";
  const std::filesystem::path log = beside / "chromium.log";
  EXPECT_TRUE(std::filesystem::exists("/usr/bin/chromium"))
      << "Debian's chromium is missing: run scripts/setup";
  const std::string cmd = "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu "
                          "--enable-logging=stderr --v=0 --window-size=1280,3000 "
                          "--virtual-time-budget=5000 --screenshot=" + shot.string() +
                          " file://" + html.string() + " > /dev/null 2> " + log.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << ReadFile(log);
  std::istringstream lines(ReadFile(log));
  int ready = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(":CONSOLE") == std::string::npos) continue;
    if (line.find("\"fleetmap report ready\"") != std::string::npos) {
      ++ready;
    } else {
      ADD_FAILURE() << "console: " << line;
    }
  }
  EXPECT_EQ(ready, 1) << ReadFile(log);
  return shot;
}

}  // namespace fleetmap::testing_util
