#include "planning/coverage/grid.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "mission/plane_geometry.h"
#include "planning/slab_geometry.h"

namespace fleetmap::planning {
namespace {

using mission::Polygon;
using mission::Ring;
using mission::Utm;

/// Even-odd scanline fill: calls set(index) for every cell whose centre is
/// inside the polygons (holes excluded).
template <typename Set>
void FillPolygons(const Grid& g, const std::vector<Polygon>& polygons, Set set) {
  std::vector<std::pair<Utm, Utm>> edges;
  auto add = [&](const Ring& r) {
    for (size_t i = 0; i < r.size(); ++i) {
      edges.emplace_back(g.ToGrid(r[i]), g.ToGrid(r[(i + 1) % r.size()]));
    }
  };
  for (const Polygon& p : polygons) {
    add(p.outer);
    for (const Ring& h : p.holes) add(h);
  }
  std::vector<double> xs;
  for (int row = 0; row < g.rows; ++row) {
    const double y = row + 0.5;
    xs.clear();
    for (const auto& [a, b] : edges) {
      if ((a.y() > y) != (b.y() > y)) {
        xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
      }
    }
    std::sort(xs.begin(), xs.end());
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cells whose centre c + 0.5 lies in [xs[k], xs[k+1]).
      const int c0 = std::max(0, static_cast<int>(std::ceil(xs[k] - 0.5)));
      const int c1 = std::min(g.cols - 1, static_cast<int>(std::ceil(xs[k + 1] - 0.5)) - 1);
      for (int c = c0; c <= c1; ++c) set(g.Index(row, c));
    }
  }
}

double DistanceToRings(const Utm& p, const std::vector<Polygon>& polygons) {
  return DistanceToPolygons(p, polygons);
}

double BoundaryDistance(const Utm& p, const std::vector<Polygon>& polygons) {
  // Distance to the rings themselves, inside or out.
  double best = 1e300;
  auto ring = [&](const Ring& r) {
    for (size_t i = 0; i < r.size(); ++i) {
      best = std::min(best, mission::PointSegmentDistanceM(p, r[i], r[(i + 1) % r.size()]));
    }
  };
  for (const Polygon& poly : polygons) {
    ring(poly.outer);
    for (const Ring& h : poly.holes) ring(h);
  }
  return best;
}

}  // namespace

Utm Grid::Center(int index) const {
  const Utm u(std::cos(angle_rad), std::sin(angle_rad)), v(-u.y(), u.x());
  return origin + (Col(index) + 0.5) * cell_w_m * u + (Row(index) + 0.5) * cell_h_m * v;
}

mission::Ring Grid::Corners(int index, double grow_u_m, double grow_v_m) const {
  const Utm u(std::cos(angle_rad), std::sin(angle_rad)), v(-u.y(), u.x());
  const Utm du = (0.5 * cell_w_m + grow_u_m) * u, dv = (0.5 * cell_h_m + grow_v_m) * v;
  const Utm c = Center(index);
  return {c - du - dv, c + du - dv, c + du + dv, c - du + dv};
}

Utm Grid::ToGrid(const Utm& p) const {
  const Utm u(std::cos(angle_rad), std::sin(angle_rad)), v(-u.y(), u.x());
  const Utm d = p - origin;
  return {d.dot(u) / cell_w_m, d.dot(v) / cell_h_m};
}

int Grid::Neighbours(int index, int out[4]) const {
  const int r = Row(index), c = Col(index);
  int n = 0;
  if (c + 1 < cols) out[n++] = index + 1;
  if (r + 1 < rows) out[n++] = index + cols;
  if (c > 0) out[n++] = index - 1;
  if (r > 0) out[n++] = index - cols;
  return n;
}

int Grid::Count(CellState s) const {
  return static_cast<int>(std::count(state.begin(), state.end(), s));
}

std::string Grid::CellName(int index) const {
  return "r" + std::to_string(Row(index)) + "c" + std::to_string(Col(index));
}

std::vector<std::pair<int, int>> BresenhamCells(const Utm& a, const Utm& b) {
  int x0 = static_cast<int>(std::floor(a.x())), y0 = static_cast<int>(std::floor(a.y()));
  const int x1 = static_cast<int>(std::floor(b.x())), y1 = static_cast<int>(std::floor(b.y()));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  std::vector<std::pair<int, int>> cells;
  while (true) {
    cells.emplace_back(y0, x0);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
  return cells;
}

namespace {

/// The grid's extent along its axes and its cell count; throws for a field
/// without area or a grid beyond max_cells.
struct Extent {
  double umin = 0, vmin = 0, width = 0, height = 0, rows = 0, cols = 0, cell_w = 0, cell_h = 0;
};
Extent ExtentOf(const GridInputs& in) {
  const Utm u(std::cos(in.angle_rad), std::sin(in.angle_rad)), v(-u.y(), u.x());
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const Polygon& p : in.flyable) {
    for (const Utm& q : p.outer) {
      umin = std::min(umin, q.dot(u));
      umax = std::max(umax, q.dot(u));
      vmin = std::min(vmin, q.dot(v));
      vmax = std::max(vmax, q.dot(v));
    }
  }
  if (umax <= umin || vmax <= vmin) throw Error(ErrorSource::kPlan, "the field is empty");
  Extent e;
  e.umin = umin;
  e.vmin = vmin;
  e.width = umax - umin;
  e.height = vmax - vmin;
  if (in.fixed_rows > 0) {
    e.rows = in.fixed_rows;
    e.cols = in.fixed_cols;
    e.cell_w = e.width / e.cols;
    e.cell_h = e.height / e.rows;
  } else {
    e.cell_w = in.cell_w_m;
    e.cell_h = in.cell_h_m;
    e.cols = std::ceil(e.width / e.cell_w);
    e.rows = std::ceil(e.height / e.cell_h);
  }
  if (e.rows * e.cols > static_cast<double>(in.max_cells)) {
    throw Error(ErrorSource::kPlan,
                "a grid of " + std::to_string(static_cast<long>(e.rows)) + " x " +
                    std::to_string(static_cast<long>(e.cols)) + " cells (" +
                    std::to_string(e.cell_w) + " x " + std::to_string(e.cell_h) +
                    " m) exceeds grid.max_cells = " + std::to_string(in.max_cells) +
                    "; fly higher, lower the overlaps or raise grid.max_cells");
  }
  return e;
}

}  // namespace

void CheckGridSize(const GridInputs& in) { ExtentOf(in); }

Grid BuildGrid(const GridInputs& in) {
  Grid g;
  g.angle_rad = in.angle_rad;
  const Utm u(std::cos(in.angle_rad), std::sin(in.angle_rad)), v(-u.y(), u.x());
  const Extent e = ExtentOf(in);
  const double umin = e.umin, vmin = e.vmin, width = e.width, height = e.height;
  const double rows_d = e.rows, cols_d = e.cols;
  g.cell_w_m = e.cell_w;
  g.cell_h_m = e.cell_h;
  g.rows = static_cast<int>(rows_d);
  g.cols = static_cast<int>(cols_d);
  // Centre the grid on the field's extent.
  const double pad_u = (g.cols * g.cell_w_m - width) / 2, pad_v = (g.rows * g.cell_h_m - height) / 2;
  g.origin = (umin - pad_u) * u + (vmin - pad_v) * v;
  const size_t n = static_cast<size_t>(g.rows) * g.cols;
  g.state.assign(n, CellState::kOutside);
  g.owner.assign(n, -1);
  FillPolygons(g, in.flyable, [&](int i) { g.state[i] = CellState::kTarget; });
  if (!in.no_fly.empty()) {
    std::vector<Polygon> zones;
    for (const Ring& r : in.no_fly) zones.push_back({r, {}});
    const double margin = 0.5 * std::min(g.cell_w_m, g.cell_h_m);
    for (size_t i = 0; i < n; ++i) {
      if (g.state[i] == CellState::kTarget &&
          DistanceToRings(g.Center(static_cast<int>(i)), zones) < margin) {
        g.state[i] = CellState::kNoFly;
      }
    }
  }
  for (size_t k = 0; k < in.shares.size(); ++k) {
    FillPolygons(g, in.shares[k], [&](int i) { g.owner[i] = static_cast<std::int16_t>(k); });
  }
  if (in.strips && in.shares.size() > 1) {
    // Internal borders: share edges that are not on the field's own boundary.
    const double eps = 1e-3 * std::min(g.cell_w_m, g.cell_h_m);
    for (const auto& share : in.shares) {
      for (const Polygon& p : share) {
        auto ring = [&](const Ring& r) {
          for (size_t i = 0; i < r.size(); ++i) {
            const Utm a = r[i], b = r[(i + 1) % r.size()];
            if (BoundaryDistance(0.5 * (a + b), in.flyable) < eps) continue;
            for (const auto& [row, col] : BresenhamCells(g.ToGrid(a), g.ToGrid(b))) {
              if (!g.Inside(row, col)) continue;
              const int idx = g.Index(row, col);
              if (g.state[idx] == CellState::kTarget) g.state[idx] = CellState::kSecurity;
            }
          }
        };
        ring(p.outer);
        for (const Ring& h : p.holes) ring(h);
      }
    }
  }
  return g;
}

}  // namespace fleetmap::planning
