#include "planning/survey/detour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mission/plane_geometry.h"
#include "tests/support/generated_fields.h"

namespace fleetmap::planning {
namespace {

using mission::SegmentRingDistanceM;
using mission::Utm;
using testing_support::Rect;

const Utm kOrigin(0, 0);

double LengthM(const Utm& a, const std::vector<Utm>& via, const Utm& b) {
  double len = 0.0;
  Utm at = a;
  for (const Utm& c : via) {
    len += (c - at).norm();
    at = c;
  }
  return len + (b - at).norm();
}

// The closest any leg of a -> via -> b comes to the ring, m.
double ClosestM(const Utm& a, const std::vector<Utm>& via, const Utm& b,
                const mission::Ring& ring) {
  double closest = 1e300;
  Utm at = a;
  for (const Utm& c : via) {
    closest = std::min(closest, SegmentRingDistanceM(at, c, ring));
    at = c;
  }
  return std::min(closest, SegmentRingDistanceM(at, b, ring));
}

TEST(Detour, AClearLegNeedsNoCorner) {
  const std::vector<Obstacle> pond = {{"pond", Rect(20, 20, Utm(0, 40))}};
  const auto via = Detour(Utm(-50, 0), Utm(50, 0), pond, 5.0, nullptr);
  ASSERT_TRUE(via);
  EXPECT_TRUE(via->empty());
}

TEST(Detour, ALegThroughAZoneGoesAroundItKeepingTheMargin) {
  const std::vector<Obstacle> pond = {{"pond", Rect(20, 20, kOrigin)}};
  const Utm a(-50, 0), b(50, 0);
  const auto via = Detour(a, b, pond, 5.0, nullptr);
  ASSERT_TRUE(via);
  ASSERT_FALSE(via->empty());
  EXPECT_GE(ClosestM(a, *via, b, pond[0].ring), 5.0 - 1e-6);
  // Round the square's corners 5 m off (at least 2 x hypot(40, 15) + 20 =
  // 105.4 m), on the grown ring (7.25 m off): no long way round.
  const double len = LengthM(a, *via, b);
  EXPECT_GT(len, 105.0);
  EXPECT_LT(len, 112.0);
}

TEST(Detour, AnEndNearAZoneLowersTheMarginToItsOwnDistance) {
  // b is 2 m from the pond: the leg may come 2 m from it, not 5, and no
  // closer.
  const std::vector<Obstacle> pond = {{"pond", Rect(20, 20, kOrigin)}};
  const Utm a(-50, 0), b(12, 0);
  const auto via = Detour(a, b, pond, 5.0, nullptr);
  ASSERT_TRUE(via);
  ASSERT_FALSE(via->empty());
  EXPECT_GE(ClosestM(a, *via, b, pond[0].ring), kEndClearanceShare * 2.0 - 1e-6);
}

TEST(Detour, AnEndInsideAZoneHasNoWayAndNamesIt) {
  const std::vector<Obstacle> zones = {{"shed", Rect(10, 10, Utm(0, 80))},
                                       {"well", Rect(20, 20, kOrigin)}};
  std::string blocking;
  EXPECT_FALSE(Detour(Utm(-50, 0), Utm(3, 3), zones, 5.0, &blocking));
  EXPECT_EQ(blocking, "well");
}

TEST(Detour, TwoZonesWithAGapNarrowerThanTheMarginAreGoneAroundBoth) {
  // Two 40 m squares 4 m apart: the gap is too narrow for 5 m on each side.
  const std::vector<Obstacle> zones = {{"north", Rect(40, 40, Utm(0, 22))},
                                       {"south", Rect(40, 40, Utm(0, -22))}};
  const Utm a(-60, 0), b(60, 0);
  const auto via = Detour(a, b, zones, 5.0, nullptr);
  ASSERT_TRUE(via);
  for (const Obstacle& z : zones) EXPECT_GE(ClosestM(a, *via, b, z.ring), 5.0 - 1e-6) << z.name;
  // Round one square's two outer corners 5 m off (2 x hypot(40, 47) + 40 =
  // 163.4 m at least), not through the gap (120 m).
  EXPECT_GT(LengthM(a, *via, b), 163.0);
  EXPECT_LT(LengthM(a, *via, b), 175.0);
}

// A pond digitised with 4 000 vertices, its shore wobbling by 0.2 m.
mission::Ring DigitisedPond(int n) {
  mission::Ring ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const double r = 40 + 12 * std::sin(7 * a) + 0.2 * std::sin(301 * a);
    ring.push_back(Utm(r * std::cos(a), r * std::sin(a)));
  }
  return ring;
}

// Issue 36, class 5: a detour round a zone of 500 vertices made planning
// take 132 s (the visibility graph grows as the cube of the vertices). The
// zone is flown round as a ring of far fewer vertices that holds it.
TEST(Detour, AZoneOfManyVerticesIsFlownRoundAsASmallerRingThatHoldsIt) {
  const mission::Ring pond = DigitisedPond(4000);
  const mission::Ring simple = ObstacleRing(pond);
  EXPECT_LT(simple.size(), 200u);
  double farthest_m = 0.0;
  for (const Utm& corner : pond) EXPECT_TRUE(mission::InsideRing(corner, simple));
  for (const Utm& corner : simple) {
    farthest_m = std::max(farthest_m, mission::PointRingDistanceM(corner, pond));
  }
  EXPECT_LE(farthest_m, 2.5 * kObstacleSimplifyM + 0.25);
  // A zone of few vertices is flown round as it is.
  const mission::Ring square = Rect(20, 20, kOrigin);
  EXPECT_EQ(ObstacleRing(square), square);
  // And the detour round the simplified ring keeps the margin from the pond.
  const std::vector<Obstacle> obstacles = {{"pond", simple}};
  const Utm a(-80, 0), b(80, 0);
  const auto via = Detour(a, b, obstacles, 5.0, nullptr);
  ASSERT_TRUE(via);
  EXPECT_GE(ClosestM(a, *via, b, pond), 5.0);
}

}  // namespace
}  // namespace fleetmap::planning
