#pragma once
// Opens a report in Debian's headless Chromium, as a user would: on a
// screen, on a phone, and printed to PDF.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace fleetmap::testing_util {

/// Runs headless Chromium on `html` with `flags` (its log in `log`); fails
/// the test when Chromium is missing or does not end well.
inline void RunChromium(const std::filesystem::path& html, const std::string& flags,
                        const std::filesystem::path& log) {
  EXPECT_TRUE(std::filesystem::exists("/usr/bin/chromium"))
      << "Debian's chromium is missing: run scripts/setup";
  const std::string cmd = "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu "
                          "--enable-logging=stderr --v=0 --virtual-time-budget=5000 " +
                          flags + " file://" + html.string() + " > /dev/null 2> " + log.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << ReadFile(log);
}

/// The page's console messages (the text Chromium quotes), in order.
inline std::vector<std::string> ConsoleMessages(const std::filesystem::path& log) {
  std::vector<std::string> out;
  // [pid:tid:time:INFO:CONSOLE:line] "text", source: file (line)
  const std::regex message("CONSOLE[:(][0-9]+\\)?\\] \"(.*)\", source:");
  std::istringstream lines(ReadFile(log));
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (line.find(":CONSOLE") == std::string::npos) continue;
    out.push_back(std::regex_search(line, m, message) ? m[1].str() : line);
  }
  return out;
}

/// Loads `html` in headless Chromium, takes a screenshot into `beside` (never
/// into OUT: fleetmap refuses to replace a report/ holding files it did not
/// write), and fails the test for each console message that is not the
/// page's own "fleetmap report ready", or when that comes other than once.
/// Returns the screenshot.
inline std::filesystem::path ExpectOpensInChromium(const std::filesystem::path& html,
                                                   const std::filesystem::path& beside) {
  const std::filesystem::path shot = beside / "screenshot.png";
  const std::filesystem::path log = beside / "chromium.log";
  RunChromium(html, "--window-size=1280,3000 --screenshot=" + shot.string(), log);
  int ready = 0;
  for (const std::string& m : ConsoleMessages(log)) {
    if (m == "fleetmap report ready") {
      ++ready;
    } else {
      ADD_FAILURE() << "console: " << m;
    }
  }
  EXPECT_EQ(ready, 1) << ReadFile(log);
  return shot;
}

/// Prints `html` to `pdf` as `chromium --headless --print-to-pdf` does and
/// returns the PDF's page count.
inline int PrintToPdf(const std::filesystem::path& html, const std::filesystem::path& pdf) {
  RunChromium(html, "--no-pdf-header-footer --print-to-pdf=" + pdf.string(),
              pdf.parent_path() / "print.log");
  const std::string bytes = ReadFile(pdf);
  const std::regex page("/Type\\s*/Page[^s]");
  return static_cast<int>(std::distance(std::sregex_iterator(bytes.begin(), bytes.end(), page),
                                        std::sregex_iterator()));
}

}  // namespace fleetmap::testing_util
