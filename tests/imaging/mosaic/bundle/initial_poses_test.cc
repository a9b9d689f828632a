// Headings the photos' own pairs contradict (issue 35, part 4): the middle
// strip of the DJI set Brighton Beach carries yaws 180 degrees from what
// its images show (its pairs with the strips beside it rotate by under 14
// degrees), and all 24 of its pairs were refused by the geotags.
#include "imaging/mosaic/bundle/initial_poses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace fleetmap::imaging::bundle {
namespace {

double Wrapped(double angle) { return std::remainder(angle, 2 * std::numbers::pi); }

TEST(TurnContradictedHeadings, AHeadingItsPairsSayIsHalfATurnOffIsTurnedRound) {
  const double pi = std::numbers::pi;
  // What each photo's pairs say against their GPS baselines: 0.3 rad,
  // give or take 25 degrees, for all four.
  const std::vector<std::vector<std::pair<double, double>>> votes = {
      {{0.3, 20.0}, {0.5, 12.0}}, {{0.1, 15.0}, {0.7, 3.0}}, {{0.3, 11.0}}, {}};
  // The second photo's tag is half a turn off; the fourth has no votes.
  std::vector<double> yaw = {0.3, 0.3 + pi, 0.35, 0.3 + pi};
  EXPECT_EQ(TurnContradictedHeadings(votes, {1, 1, 1, 1}, &yaw), 1);
  EXPECT_NEAR(Wrapped(yaw[0] - 0.3), 0.0, 1e-12);
  EXPECT_NEAR(Wrapped(yaw[1] - 0.3), 0.0, 1e-12);  // its tag's own angle, turned
  EXPECT_NEAR(Wrapped(yaw[2] - 0.35), 0.0, 1e-12);  // 3 degrees off: the tag stays
  EXPECT_NEAR(Wrapped(yaw[3] - 0.3 - pi), 0.0, 1e-12);  // nothing to go on
  // A photo without a tag is not the tags' to turn.
  std::vector<double> untagged = {0.3 + pi};
  EXPECT_EQ(TurnContradictedHeadings({{{0.3, 10.0}}}, {0}, &untagged), 0);
}

}  // namespace
}  // namespace fleetmap::imaging::bundle
