#include "planning/survey/grid_angle_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fleetmap::planning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Done time with its least at `best_deg` (a quarter turn round), growing
/// 10 s a degree; QoS 1 except within `low_qos_deg` of 10 degrees, where the
/// fleet is done 100 s sooner but photographs 5 points less.
AngleScorer Valley(double best_deg, double low_qos_deg = 0.0) {
  return [=](double a) {
    double d = std::abs(std::fmod(a / kDeg - best_deg, 90.0));
    d = std::min(d, 90.0 - d);
    AngleScore e{a, 1000.0 + 10.0 * d, 1.0};
    if (std::abs(a / kDeg - 10.0) < low_qos_deg) e = {a, 500.0, 0.95};
    return e;
  };
}

bool Has(const std::vector<double>& angles_rad, double deg, double within_deg) {
  return std::any_of(angles_rad.begin(), angles_rad.end(),
                     [&](double a) { return std::abs(a / kDeg - deg) <= within_deg; });
}

TEST(GridAngleSearch, FindsTheBestAngleToATenthOfAStepAndPlansTheFieldsAnglesFirst) {
  const std::vector<double> field = {0.0, 30.0 * kDeg};
  const AngleSearch s = SearchGridAngles(field, 1.0, Valley(57.34));
  ASSERT_GE(s.to_plan_rad.size(), 3u);
  EXPECT_EQ(s.field_angles, 2u);
  EXPECT_DOUBLE_EQ(s.to_plan_rad[0], 0.0);
  EXPECT_DOUBLE_EQ(s.to_plan_rad[1], 30.0 * kDeg);
  EXPECT_NEAR(s.to_plan_rad[2] / kDeg, 57.3, 0.05);  // the best, refined
  // Every degree of the quarter turn was scored, and the refinement round it.
  EXPECT_GE(s.scored.size(), 2u + 88u + 10u);
  for (int d = 0; d < 90; ++d) {
    EXPECT_TRUE(std::any_of(s.scored.begin(), s.scored.end(), [&](const AngleScore& e) {
      return std::abs(e.angle_rad / kDeg - d) < 1e-6;
    })) << d;
  }
  // The searched angles planned in full are a step apart at least.
  for (size_t i = s.field_angles; i < s.to_plan_rad.size(); ++i) {
    for (size_t j = i + 1; j < s.to_plan_rad.size(); ++j) {
      EXPECT_GE(std::abs(s.to_plan_rad[i] - s.to_plan_rad[j]) / kDeg, 1.0 - 1e-6);
    }
  }
}

TEST(GridAngleSearch, AnAngleThatPhotographsLessIsNotKeptHoweverSoonItIsDone) {
  const AngleSearch s = SearchGridAngles({0.0}, 1.0, Valley(57.0, 3.0));
  EXPECT_FALSE(Has({s.to_plan_rad.begin() + 1, s.to_plan_rad.end()}, 10.0, 3.0));
  EXPECT_TRUE(Has(s.to_plan_rad, 57.0, 0.05));
}

TEST(GridAngleSearch, AStepOfZeroKeepsTheFieldsAnglesAlone) {
  int calls = 0;
  const AngleSearch s = SearchGridAngles({0.0, 0.5}, 0.0, [&](double a) {
    ++calls;
    return AngleScore{a, 1.0, 1.0};
  });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(s.to_plan_rad, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(s.field_angles, 2u);
}

}  // namespace
}  // namespace fleetmap::planning
