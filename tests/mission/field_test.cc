#include "mission/field.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fleetmap::mission {
namespace {

Ring Rect(double x0, double y0, double w, double h) {
  return {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
}

TEST(Field, AreaAndPerimeterMatchHandComputedValues) {
  Field f;
  // An L: 300 x 200 rectangle minus a 100 x 120 corner = 60000 - 12000.
  f.boundary = {{500000, 4400000}, {500300, 4400000}, {500300, 4400080},
                {500200, 4400080}, {500200, 4400200}, {500000, 4400200}};
  EXPECT_NEAR(f.GrossAreaM2(), 48000.0, 1e-6);
  EXPECT_NEAR(f.PerimeterM(), 300 + 80 + 100 + 120 + 200 + 200, 1e-6);
  f.no_fly.push_back({"well", Rect(500010, 4400010, 10, 20)});
  EXPECT_NEAR(f.NetAreaM2(), 48000.0 - 200.0, 1e-6);
  EXPECT_TRUE(f.Problems().empty());
}

TEST(Field, ReportsSelfIntersectingBoundary) {
  Field f;
  f.boundary = {{0, 0}, {100, 100}, {100, 0}, {0, 100}};  // a bow tie
  auto p = f.Problems();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("self-intersecting"), std::string::npos) << p[0];
}

// A 1 km circle of `n` vertices.
Ring Circle(int n) {
  Ring r;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.141592653589793 * i / n;
    r.push_back({1000 * std::cos(a), 1000 * std::sin(a)});
  }
  return r;
}

TEST(Polygon, ALargeRingIsCheckedEdgeAgainstNearbyEdgesAndTheFirstCrossingNamed) {
  Ring ring = Circle(4000);
  EXPECT_EQ(RingProblem(ring), "");
  // Vertex 1001 (1-based) pulled across the field to just outside vertex
  // 3001: edge 1000-1001 crosses the boundary there, and no earlier edge
  // crosses anything.
  ring[1000] = ring[3000] * 1.01;
  const std::string why = RingProblem(ring);
  EXPECT_EQ(why.rfind("is self-intersecting: edge 1000-1001 crosses edge 300", 0), 0u) << why;
  // A vertex that touches another edge, far along the ring.
  ring = Circle(4000);
  ring[2000] = (ring[10] + ring[11]) / 2;
  EXPECT_EQ(RingProblem(ring).rfind("is self-intersecting: edge 11-12 crosses edge 2000-2001", 0),
            0u) << RingProblem(ring);
}

TEST(Polygon, ACombOfLongEdgesIsCheckedToo) {
  // 30 teeth 1 km long on a spine at x = 0: every tooth's edges span the
  // field, the case a grid of small cells handles worst.
  Ring comb{{0, 0}};
  for (int k = 0; k < 30; ++k) {
    const double y = 40.0 * k;
    comb.insert(comb.end(), {{1000, y}, {1000, y + 20}, {10, y + 20}, {10, y + 40}});
  }
  comb.back() = {0, 1200};  // the last gap's top closes onto the spine
  EXPECT_EQ(RingProblem(comb), "");
  comb[8] = {0, 60};  // a gap's corner on the spine
  EXPECT_EQ(RingProblem(comb).rfind("is self-intersecting: edge 8-9 crosses edge", 0), 0u)
      << RingProblem(comb);
}

TEST(Field, ReportsTooFewVerticesAndZeroArea) {
  Field f;
  f.boundary = {{0, 0}, {1, 1}};
  EXPECT_NE(f.Problems().at(0).find("at least 3"), std::string::npos);
  f.boundary = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_NE(f.Problems().at(0).find("zero area"), std::string::npos);
}

TEST(Field, ReportsNoFlyZoneOutsideTheField) {
  Field f;
  f.boundary = Rect(0, 0, 100, 100);
  f.no_fly.push_back({"barn", Rect(200, 200, 10, 10)});
  auto p = f.Problems();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("'barn' lies outside"), std::string::npos) << p[0];
}

TEST(Field, ReportsNoFlyZoneCoveringEverything) {
  Field f;
  f.boundary = Rect(0, 0, 100, 100);
  f.no_fly.push_back({"lake", Rect(-10, -10, 120, 120)});
  auto p = f.Problems();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("cover the whole field"), std::string::npos) << p[0];
}

TEST(Polygon, BooleanOperationsConserveArea) {
  std::vector<Polygon> a{{Rect(0, 0, 100, 100), {}}};
  std::vector<Polygon> b{{Rect(50, 0, 100, 100), {}}};
  EXPECT_NEAR(AreaM2(Intersection(a, b)), 5000.0, 1e-6);
  EXPECT_NEAR(AreaM2(Difference(a, b)), 5000.0, 1e-6);
  EXPECT_NEAR(AreaM2(Union(a, b)), 15000.0, 1e-6);
}

}  // namespace
}  // namespace fleetmap::mission
