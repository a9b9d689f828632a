#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "pipeline/progress.h"

namespace fleetmap::pipeline {
namespace {

TEST(Progress, PlainOutputPrintsEveryQuarterOnce) {
  std::ostringstream out;
  ProgressPrinter p(out, "capture", "photos");
  const ProgressFn fn = p.Fn();
  for (long long i = 1; i <= 200; ++i) fn(i, 200);
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4) << text;
  EXPECT_NE(text.find("capture: 25 % (50/200 photos), ETA"), std::string::npos) << text;
  EXPECT_NE(text.find("capture: 100 % (200/200 photos), done in"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);  // not a terminal: no carriage returns
}

TEST(Progress, NothingToDoPrintsNothing) {
  std::ostringstream out;
  ProgressPrinter p(out, "mosaic", "rows");
  p.Fn()(0, 0);
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace fleetmap::pipeline
