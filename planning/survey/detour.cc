#include "planning/survey/detour.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <ogr_geometry.h>

#include "mission/plane_geometry.h"

namespace fleetmap::planning {
namespace {

using mission::Utm;

// With round joins of 4 segments a quarter circle, a chord between two
// neighbouring corners of a ring grown by r stays r cos(22.5 deg) = 0.92 r
// from the obstacle: growing by 1.25 x the clearance (and 1 m) keeps every
// edge along the grown ring clear.
constexpr int kQuarterSegments = 2;
constexpr double kGrowth = 1.25;
constexpr double kGrowthM = 1.0;

// What a leg from a to b must keep from each obstacle: the margin, or less
// near an end that is itself closer.
struct Clearances {
  std::vector<double> clearance;
  std::vector<mission::Box> bounds;
};

Clearances ClearancesFor(const Utm& a, const Utm& b, const std::vector<Obstacle>& obstacles,
                         double margin_m) {
  Clearances c;
  for (const Obstacle& o : obstacles) {
    c.clearance.push_back(std::min(
        margin_m, kEndClearanceShare * std::min(mission::PointRingDistanceM(a, o.ring),
                                                mission::PointRingDistanceM(b, o.ring))));
    c.bounds.push_back(mission::BoundsOf(o.ring));
  }
  return c;
}

// A leg is clear when it keeps each obstacle's clearance, and never
// touches one (a clearance of 0 means an end is inside it).
bool LegClear(const Utm& u, const Utm& v, const std::vector<Obstacle>& obstacles,
              const Clearances& c) {
  for (size_t k = 0; k < obstacles.size(); ++k) {
    const double m = c.clearance[k];
    const mission::Box& box = c.bounds[k];
    if (std::max(u.x(), v.x()) < box.min.x() - m || std::min(u.x(), v.x()) > box.max.x() + m ||
        std::max(u.y(), v.y()) < box.min.y() - m || std::min(u.y(), v.y()) > box.max.y() + m) {
      continue;
    }
    const double d = mission::SegmentRingDistanceM(u, v, obstacles[k].ring);
    if (d <= 0.0 || d < m - 1e-9) return false;
  }
  return true;
}

// The graph's nodes: the two ends, then the corners of every grown
// obstacle that are themselves clear of all the obstacles.
std::vector<Utm> DetourNodes(const Utm& a, const Utm& b, const std::vector<Obstacle>& obstacles,
                             const Clearances& c) {
  std::vector<Utm> node = {a, b};
  for (size_t k = 0; k < obstacles.size(); ++k) {
    const std::unique_ptr<OGRGeometry> shape =
        mission::ToOgr(mission::Polygon{obstacles[k].ring, {}});
    const std::unique_ptr<OGRGeometry> grown(
        shape->Buffer(kGrowth * c.clearance[k] + kGrowthM, kQuarterSegments));
    if (!grown) continue;
    for (const mission::Polygon& p : mission::PolygonsOf(*grown)) {
      for (const Utm& corner : p.outer) {
        bool ok = true;
        for (size_t j = 0; j < obstacles.size() && ok; ++j) {
          ok = mission::PointRingDistanceM(corner, obstacles[j].ring) >=
               std::max(c.clearance[j], 1e-6);
        }
        if (ok) node.push_back(corner);
      }
    }
  }
  return node;
}

// Dijkstra from node 0 to node 1 on the visibility graph, edges tested as
// they are relaxed: each node's predecessor (-1: unreached).
std::vector<int> ShortestPath(const std::vector<Utm>& node,
                              const std::function<bool(const Utm&, const Utm&)>& clear) {
  const size_t n = node.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> prev(n, -1);
  std::vector<char> done(n, 0);
  dist[0] = 0.0;
  for (;;) {
    int u = -1;
    for (size_t i = 0; i < n; ++i) {
      if (!done[i] && dist[i] < std::numeric_limits<double>::infinity() &&
          (u < 0 || dist[i] < dist[u])) {
        u = static_cast<int>(i);
      }
    }
    if (u < 0 || u == 1) break;
    done[u] = 1;
    for (size_t v = 1; v < n; ++v) {
      if (done[v]) continue;
      const double d = dist[u] + (node[v] - node[u]).norm();
      if (d < dist[v] && clear(node[u], node[v])) {
        dist[v] = d;
        prev[v] = u;
      }
    }
  }
  return prev;
}

}  // namespace

std::optional<std::vector<Utm>> Detour(const Utm& a, const Utm& b,
                                       const std::vector<Obstacle>& obstacles, double margin_m,
                                       std::string* blocking) {
  const Clearances c = ClearancesFor(a, b, obstacles, margin_m);
  auto clear = [&](const Utm& u, const Utm& v) { return LegClear(u, v, obstacles, c); };
  if (clear(a, b)) return std::vector<Utm>{};
  const std::vector<Utm> node = DetourNodes(a, b, obstacles, c);
  const std::vector<int> prev = ShortestPath(node, clear);
  if (prev[1] < 0) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Obstacle& o : obstacles) {
      const double d = mission::SegmentRingDistanceM(a, b, o.ring);
      if (d < nearest) {
        nearest = d;
        if (blocking) *blocking = o.name;
      }
    }
    return std::nullopt;
  }
  std::vector<Utm> via;
  for (int v = prev[1]; v > 0; v = prev[v]) via.push_back(node[v]);
  std::reverse(via.begin(), via.end());
  return via;
}

std::vector<Obstacle> ObstaclesOf(const mission::Field& field) {
  std::vector<Obstacle> out;
  for (const mission::NoFlyZone& z : field.no_fly) out.push_back({z.name, ObstacleRing(z.ring)});
  return out;
}

mission::Ring ObstacleRing(const mission::Ring& ring) {
  if (ring.size() <= kMaxExactObstacleVertices) return ring;
  // Douglas-Peucker moves the boundary by at most its tolerance, so the
  // ring grown by 1.5 tolerances and simplified by one still holds the
  // zone, at least half a tolerance clear of it.
  const std::unique_ptr<OGRGeometry> shape = mission::ToOgr(mission::Polygon{ring, {}});
  const std::unique_ptr<OGRGeometry> grown(
      shape->Buffer(1.5 * kObstacleSimplifyM, kQuarterSegments));
  if (!grown) return ring;
  const std::unique_ptr<OGRGeometry> simple(grown->SimplifyPreserveTopology(kObstacleSimplifyM));
  if (!simple) return ring;
  // Its largest part's outer ring: slivers and holes the simplification
  // may leave (a shore digitised at 1 cm) are filled, which only grows it.
  const std::vector<mission::Polygon> parts = mission::PolygonsOf(*simple);
  const auto largest = std::max_element(parts.begin(), parts.end(), [](const auto& a, const auto& b) {
    return a.AreaM2() < b.AreaM2();
  });
  if (largest == parts.end() || largest->outer.size() >= ring.size()) return ring;
  for (const Utm& corner : ring) {
    if (!mission::InsideRing(corner, largest->outer)) return ring;
  }
  return largest->outer;
}

std::function<std::vector<mission::Utm>(const mission::Utm&, const mission::Utm&)> DetourRoute(
    std::vector<Obstacle> obstacles, double margin_m) {
  return [obstacles = std::move(obstacles), margin_m](const mission::Utm& a, const mission::Utm& b) {
    std::string blocking;
    return Detour(a, b, obstacles, margin_m, &blocking).value_or(std::vector<mission::Utm>{});
  };
}

}  // namespace fleetmap::planning
