#include "planning/survey/photo_coverage.h"

#include <algorithm>
#include <cmath>

#include "mission/plane_geometry.h"

namespace fleetmap::planning {
namespace {

using mission::Utm;

// The cell grown by (du, dv) on each side lies inside the footprint.
bool Holds(const Grid& g, int cell, double du, double dv, const mission::Ring& q) {
  for (const Utm& corner : g.Corners(cell, du, dv)) {
    if (!mission::InsideRing(corner, q)) return false;
  }
  return true;
}

// How well each view holds each cell: 2 with the margin, 1 wholly, by usable
// views; -1 wholly by a flagged one only.
std::vector<int> BestHold(const SurveyPlan& plan, double du, double dv,
                          const std::vector<PhotoView>& views) {
  const Grid& g = plan.grid;
  std::vector<int> best(g.state.size(), 0);
  for (const PhotoView& view : views) {
    const mission::Ring ring(view.corners.begin(), view.corners.end());
    Utm lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (const Utm& c : view.corners) {
      const Utm gc = g.ToGrid(c);
      lo = lo.cwiseMin(gc);
      hi = hi.cwiseMax(gc);
    }
    const int c0 = std::max(0, static_cast<int>(std::floor(lo.x())));
    const int c1 = std::min(g.cols - 1, static_cast<int>(std::floor(hi.x())));
    const int r0 = std::max(0, static_cast<int>(std::floor(lo.y())));
    const int r1 = std::min(g.rows - 1, static_cast<int>(std::floor(hi.y())));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        const int i = g.Index(r, c);
        if (best[i] == 2 || !Holds(g, i, 0, 0, ring)) continue;
        const int hold = !view.usable ? -1 : Holds(g, i, du, dv, ring) ? 2 : 1;
        best[i] = best[i] == 0 ? hold : std::max(best[i], hold);
      }
    }
  }
  return best;
}

bool IsTarget(CellState s) { return s == CellState::kTarget || s == CellState::kSecurity; }

}  // namespace

CellCheck CheckCells(const SurveyPlan& plan, const GridOptions& options,
                     const std::vector<PhotoView>& views) {
  const Grid& g = plan.grid;
  // The plan's footprint is the cell grown by the overlaps: cell / (1 - overlap).
  const bool footprint = options.mode == GridMode::kFootprint;
  const double du = footprint ? kWeakMarginFraction * g.cell_w_m * options.side_overlap /
                                    (2 * (1 - options.side_overlap))
                              : 0.0;
  const double dv = footprint ? kWeakMarginFraction * g.cell_h_m * options.front_overlap /
                                    (2 * (1 - options.front_overlap))
                              : 0.0;
  const std::vector<int> best = BestHold(plan, du, dv, views);
  CellCheck out;
  out.cover.assign(g.state.size(), CellCover::kNotTarget);
  for (size_t i = 0; i < g.state.size(); ++i) {
    if (!IsTarget(g.state[i])) continue;
    ++out.target_cells;
    const int cell = static_cast<int>(i);
    if (best[i] == 2) {
      out.cover[i] = CellCover::kCovered;
      out.covered.push_back(cell);
    } else if (best[i] == 0) {
      out.cover[i] = CellCover::kMissed;
      out.missed.push_back(cell);
    } else {
      out.cover[i] = CellCover::kWeak;
      out.weak.push_back(cell);
      out.why_weak[cell] = best[i] < 0 ? "seen only in flagged photos"
                                       : "the photos that hold it leave less than the asked "
                                         "front or side overlap around it";
    }
  }
  return out;
}

double CaptureRadiusM(const Grid& grid) { return std::min(grid.cell_w_m, grid.cell_h_m) / 2; }

std::vector<CapturePoint> MatchCapturePoints(const SurveyPlan& plan,
                                             const std::vector<PhotoView>& views) {
  std::vector<CapturePoint> points;
  for (const VehiclePlan& v : plan.vehicles) {
    for (size_t k = 0; k < v.flight.waypoints.size(); ++k) {
      const mission::Waypoint& w = v.flight.waypoints[k];
      if (w.action != mission::WaypointAction::kPhoto) continue;
      const Utm at = plan.grid.ToGrid(w.utm);
      const int row = static_cast<int>(std::floor(at.y())), col = static_cast<int>(std::floor(at.x()));
      CapturePoint p{v.id, static_cast<int>(k), w.utm, w.altitude_m,
                     plan.grid.Inside(row, col) ? plan.grid.Index(row, col) : -1, -1, INFINITY};
      for (size_t i = 0; i < views.size(); ++i) {
        const double d = (views[i].position - w.utm).norm();
        if (d < p.distance_m) {
          p.distance_m = d;
          p.nearest_photo = static_cast<int>(i);
        }
      }
      points.push_back(p);
    }
  }
  return points;
}

}  // namespace fleetmap::planning
