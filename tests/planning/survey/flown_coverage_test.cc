#include "planning/survey/flown_coverage.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mission/polygon.h"

namespace fleetmap::planning {
namespace {

/// A 4 x 6 grid of 10 x 5 m cells, all targets, rotated by 30 degrees.
SurveyPlan FourBySix() {
  SurveyPlan p;
  p.grid.origin = mission::Utm(500000, 4000000);
  p.grid.angle_rad = 0.5235987755982988;
  p.grid.cell_w_m = 10.0;
  p.grid.cell_h_m = 5.0;
  p.grid.rows = 4;
  p.grid.cols = 6;
  p.grid.state.assign(24, CellState::kTarget);
  p.grid.owner.assign(24, 0);
  p.target_cells = 24;
  return p;
}

TEST(FlownCoverage, ACellCountsWhenAPhotoFootprintHoldsAllOfIt) {
  const SurveyPlan p = FourBySix();
  const Grid& g = p.grid;
  // Over cell r1c2 with a footprint of 3.5 x 2.5 cells: along the rows it
  // spans columns 0.75 to 4.25, so it holds c1..c3; across, rows 0.25 to
  // 2.75, so only r1.
  const mission::Utm centre = g.Center(g.Index(1, 2));
  FlownCoverage f = MeasureFlownCoverage(p, {{centre, 35.0, 12.5}});
  EXPECT_EQ(f.photographed_cells, 3);
  EXPECT_EQ(f.missed.size(), 21u);
  EXPECT_NEAR(f.qos, 3.0 / 24.0, 1e-12);
  // 2 m off along the rows it still holds c1..c3 (from column 0.95); 3 m
  // off (from 1.05), it loses c1.
  const mission::Utm u(std::cos(g.angle_rad), std::sin(g.angle_rad));
  EXPECT_EQ(MeasureFlownCoverage(p, {{centre + 2.0 * u, 35.0, 12.5}}).photographed_cells, 3);
  EXPECT_EQ(MeasureFlownCoverage(p, {{centre + 3.0 * u, 35.0, 12.5}}).photographed_cells, 2);
  // A photo off the grid's corner holds nothing; none is no coverage.
  EXPECT_EQ(MeasureFlownCoverage(p, {{g.origin - 20.0 * u, 35.0, 12.5}}).photographed_cells, 0);
  EXPECT_EQ(MeasureFlownCoverage(p, {}).qos, 0.0);
}

TEST(FlownCoverage, OnlyTargetCellsCount) {
  SurveyPlan p = FourBySix();
  p.grid.state[p.grid.Index(1, 3)] = CellState::kNoFly;
  p.grid.state[p.grid.Index(1, 1)] = CellState::kOutside;
  p.target_cells = 22;
  const FlownCoverage f =
      MeasureFlownCoverage(p, {{p.grid.Center(p.grid.Index(1, 2)), 35.0, 12.5}});
  EXPECT_EQ(f.photographed_cells, 1);
  EXPECT_EQ(f.missed.size(), 21u);
}

TEST(FlownCoverage, MissedCellsAreCounterClockwisePolygons) {
  const SurveyPlan p = FourBySix();
  const mission::GeoFrame frame = mission::GeoFrame::ForZone(30, true);
  const nlohmann::json j = nlohmann::json::parse(MissedCellsGeoJson(p.grid, {0, 7}, frame));
  ASSERT_EQ(j["features"].size(), 2u);
  EXPECT_EQ(j["features"][1]["properties"]["cell"], p.grid.CellName(7));
  for (const auto& f : j["features"]) {
    const auto& ring = f["geometry"]["coordinates"][0];
    ASSERT_EQ(ring.size(), 5u);
    EXPECT_EQ(ring.front(), ring.back());
    double twice_area = 0.0;  // shoelace in lon, lat: > 0 is counter-clockwise
    for (size_t k = 0; k + 1 < ring.size(); ++k) {
      twice_area += ring[k][0].get<double>() * ring[k + 1][1].get<double>() -
                    ring[k + 1][0].get<double>() * ring[k][1].get<double>();
    }
    EXPECT_GT(twice_area, 0.0);
  }
}

}  // namespace
}  // namespace fleetmap::planning
