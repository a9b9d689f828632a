#include "planning/survey/flown_coverage.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/json_text.h"
#include "planning/survey/plan_export.h"

namespace fleetmap::planning {

using nlohmann::json;

FlownCoverage MeasureFlownCoverage(const SurveyPlan& plan, const std::vector<TakenPhoto>& photos) {
  const Grid& g = plan.grid;
  FlownCoverage out;
  out.target_cells = plan.target_cells;
  std::vector<char> shot(g.state.size(), 0);
  for (const TakenPhoto& p : photos) {
    // In cell units: the footprint spans [x - w/2, x + w/2] x [y - h/2, y + h/2].
    const mission::Utm at = g.ToGrid(p.position);
    const double hw = 0.5 * p.footprint_w_m / g.cell_w_m, hh = 0.5 * p.footprint_h_m / g.cell_h_m;
    const int c0 = std::max(0, static_cast<int>(std::ceil(at.x() - hw - 1e-9)));
    const int c1 = std::min(g.cols, static_cast<int>(std::floor(at.x() + hw + 1e-9)));
    const int r0 = std::max(0, static_cast<int>(std::ceil(at.y() - hh - 1e-9)));
    const int r1 = std::min(g.rows, static_cast<int>(std::floor(at.y() + hh + 1e-9)));
    for (int r = r0; r < r1; ++r) {
      for (int c = c0; c < c1; ++c) shot[g.Index(r, c)] = 1;  // cell [c, c+1) x [r, r+1)
    }
  }
  for (int i = 0; i < static_cast<int>(g.state.size()); ++i) {
    if (g.state[i] != CellState::kTarget && g.state[i] != CellState::kSecurity) continue;
    if (shot[i]) {
      ++out.photographed_cells;
    } else {
      out.missed.push_back(i);
    }
  }
  out.qos = out.target_cells > 0 ? static_cast<double>(out.photographed_cells) / out.target_cells
                                 : 0.0;
  return out;
}

std::string MissedCellsGeoJson(const Grid& g, const std::vector<int>& missed,
                               const mission::GeoFrame& frame) {
  json features = json::array();
  for (int i : missed) {
    const json ring = GeoJsonRing(g.Corners(i), frame);
    features.push_back({{"type", "Feature"},
                        {"properties", {{"cell", g.CellName(i)}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
  }
  return JsonText({{"type", "FeatureCollection"}, {"name", "missed_cells"}, {"features", features}},
                  1) +
         "\n";
}

}  // namespace fleetmap::planning
