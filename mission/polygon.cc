#include "mission/polygon.h"

#include <ogr_geometry.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace fleetmap::mission {
namespace {

std::unique_ptr<OGRLinearRing> ToOgrRing(const Ring& ring) {
  auto r = std::make_unique<OGRLinearRing>();
  for (const Utm& p : ring) r->addPoint(p.x(), p.y());
  if (!ring.empty()) r->addPoint(ring.front().x(), ring.front().y());
  return r;
}

Ring FromOgrRing(const OGRLinearRing& r) {
  Ring ring;
  const int n = r.getNumPoints();
  for (int i = 0; i < n; ++i) ring.emplace_back(r.getX(i), r.getY(i));
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  return ring;
}

void CollectPolygons(const OGRGeometry& g, std::vector<Polygon>* out) {
  const auto type = wkbFlatten(g.getGeometryType());
  if (type == wkbPolygon) {
    const auto& p = *g.toPolygon();
    if (p.IsEmpty()) return;
    Polygon poly;
    poly.outer = FromOgrRing(*p.getExteriorRing());
    for (int i = 0; i < p.getNumInteriorRings(); ++i) {
      poly.holes.push_back(FromOgrRing(*p.getInteriorRing(i)));
    }
    out->push_back(std::move(poly));
  } else if (type == wkbMultiPolygon || type == wkbGeometryCollection) {
    const auto& c = *g.toGeometryCollection();
    for (int i = 0; i < c.getNumGeometries(); ++i) {
      CollectPolygons(*c.getGeometryRef(i), out);
    }
  }
}

template <typename Op>
std::vector<Polygon> Boolean(const std::vector<Polygon>& a,
                             const std::vector<Polygon>& b, Op op,
                             const char* name) {
  auto ga = ToOgr(a);
  auto gb = ToOgr(b);
  std::unique_ptr<OGRGeometry> r(op(*ga, *gb));
  if (!r) {
    throw Error(ErrorSource::kGeodesy, std::string("polygon ") + name +
                               " failed (is GDAL built with GEOS?)", ExitCode::kStageFailed);
  }
  return PolygonsOf(*r);
}

// Whether edges i and j of the ring touch or cross (adjacent edges share a
// vertex and do not count).
bool EdgesTouch(const Ring& ring, size_t i, size_t j) {
  const size_t n = ring.size();
  if (i == j || (j + 1) % n == i || (i + 1) % n == j) return false;
  auto cross = [](const Utm& a, const Utm& b, const Utm& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  auto on_segment = [&](const Utm& a, const Utm& b, const Utm& p) {
    return std::abs(cross(a, b, p)) < 1e-9 && p.x() >= std::min(a.x(), b.x()) - 1e-9 &&
           p.x() <= std::max(a.x(), b.x()) + 1e-9 && p.y() >= std::min(a.y(), b.y()) - 1e-9 &&
           p.y() <= std::max(a.y(), b.y()) + 1e-9;
  };
  const Utm &a = ring[i], &b = ring[(i + 1) % n];
  const Utm &c = ring[j], &d = ring[(j + 1) % n];
  const double d1 = cross(c, d, a), d2 = cross(c, d, b);
  const double d3 = cross(a, b, c), d4 = cross(a, b, d);
  const bool proper = ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 &&
                      d3 != 0 && d4 != 0;
  return proper || on_segment(c, d, a) || on_segment(c, d, b) || on_segment(a, b, c) ||
         on_segment(a, b, d);
}

// The first pair (i < j, in that order) of edges that touch, if any. Edges
// are bucketed in a uniform grid whose cells are about as large as a
// typical edge, and only edges sharing a cell are compared: near-linear for
// a digitised or surveyed boundary, where edges are short against the
// field, instead of all n^2 / 2 pairs (a 50 000-vertex field took 13 s).
std::optional<std::pair<size_t, size_t>> FirstTouchingEdges(const Ring& ring) {
  const size_t n = ring.size();
  std::optional<std::pair<size_t, size_t>> first;
  auto consider = [&](size_t i, size_t j) {
    if (i > j) std::swap(i, j);
    if (first && std::make_pair(i, j) >= *first) return;
    if (EdgesTouch(ring, i, j)) first = std::make_pair(i, j);
  };
  if (n < 64) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) consider(i, j);
    }
    return first;
  }
  std::vector<double> extent(n);
  Box box = BoundsOf(ring);
  for (size_t i = 0; i < n; ++i) {
    const Utm d = (ring[(i + 1) % n] - ring[i]).cwiseAbs();
    extent[i] = std::max(d.x(), d.y());
  }
  std::vector<double> sorted = extent;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double span = std::max(box.WidthM(), box.HeightM());
  double cell = std::max({sorted[n / 2], span / 1e6, 1e-6});
  // (cell key, edge): one entry per cell an edge's box covers. Coarser
  // cells when a few long edges would cover too many.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;
  for (int attempt = 0; attempt < 40; ++attempt, cell *= 2) {
    entries.clear();
    size_t budget = 16 * n;
    bool fits = true;
    for (size_t i = 0; i < n && fits; ++i) {
      const Utm& a = ring[i];
      const Utm& b = ring[(i + 1) % n];
      const auto x0 = static_cast<std::uint64_t>((std::min(a.x(), b.x()) - box.min.x()) / cell);
      const auto x1 = static_cast<std::uint64_t>((std::max(a.x(), b.x()) - box.min.x()) / cell);
      const auto y0 = static_cast<std::uint64_t>((std::min(a.y(), b.y()) - box.min.y()) / cell);
      const auto y1 = static_cast<std::uint64_t>((std::max(a.y(), b.y()) - box.min.y()) / cell);
      const std::uint64_t cells = (x1 - x0 + 1) * (y1 - y0 + 1);
      if (cells > budget) {
        fits = false;
        break;
      }
      budget -= cells;
      for (std::uint64_t x = x0; x <= x1; ++x) {
        for (std::uint64_t y = y0; y <= y1; ++y) {
          entries.emplace_back((x << 32) | y, static_cast<std::uint32_t>(i));
        }
      }
    }
    if (fits) break;
  }
  std::sort(entries.begin(), entries.end());
  for (size_t run = 0; run < entries.size();) {
    size_t end = run;
    while (end < entries.size() && entries[end].first == entries[run].first) ++end;
    for (size_t p = run; p < end; ++p) {
      for (size_t q = p + 1; q < end; ++q) consider(entries[p].second, entries[q].second);
    }
    run = end;
  }
  return first;
}

}  // namespace

Ring Wound(const Ring& ring, Winding winding) {
  const bool ccw = SignedAreaM2(ring) > 0;
  if (ccw == (winding == Winding::kCounterClockwise)) return ring;
  return Ring(ring.rbegin(), ring.rend());
}

double SignedAreaM2(const Ring& ring) {
  const size_t n = ring.size();
  if (n < 3) return 0.0;
  // Shift to the first vertex to keep precision with UTM-sized coordinates.
  const Utm o = ring[0];
  double twice = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Utm a = ring[i] - o, b = ring[(i + 1) % n] - o;
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

double RingLengthM(const Ring& ring) {
  double len = 0.0;
  for (size_t i = 0; i < ring.size(); ++i) {
    len += (ring[(i + 1) % ring.size()] - ring[i]).norm();
  }
  return len;
}

Box BoundsOf(const Ring& ring) {
  Box b;
  if (ring.empty()) return b;
  b.min = b.max = ring[0];
  for (const Utm& p : ring) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

double Polygon::AreaM2() const {
  double a = std::abs(SignedAreaM2(outer));
  for (const Ring& h : holes) a -= std::abs(SignedAreaM2(h));
  return a;
}

double Polygon::PerimeterM() const {
  double len = RingLengthM(outer);
  for (const Ring& h : holes) len += RingLengthM(h);
  return len;
}

std::string RingProblem(const Ring& ring) {
  for (const Utm& p : ring) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
      return "has a non-finite coordinate";
    }
  }
  Ring distinct;
  for (const Utm& p : ring) {
    if (distinct.empty() || (p - distinct.back()).norm() > 1e-6) {
      distinct.push_back(p);
    }
  }
  if (distinct.size() > 1 && (distinct.front() - distinct.back()).norm() < 1e-6) {
    distinct.pop_back();
  }
  if (distinct.size() < 3) {
    return "has " + std::to_string(distinct.size()) +
           " distinct vertices; a polygon needs at least 3";
  }
  // Any two non-adjacent edges that touch make the ring self-intersecting.
  if (const auto pair = FirstTouchingEdges(distinct)) {
    const size_t n = distinct.size(), i = pair->first, j = pair->second;
    std::ostringstream s;
    s << "is self-intersecting: edge " << i + 1 << "-" << (i + 1) % n + 1 << " crosses edge "
      << j + 1 << "-" << (j + 1) % n + 1;
    return s.str();
  }
  // Isoperimetric quotient 4 pi A / L^2: 1 for a disc, 0.785 for a square,
  // below 1e-3 only for slivers thinner than about 1:3000.
  const double area = std::abs(SignedAreaM2(distinct));
  const double length = RingLengthM(distinct);
  if (area < 1e-6 || 4.0 * std::numbers::pi * area / (length * length) < 1e-3) {
    std::ostringstream s;
    s << "has zero area (" << area << " m^2 for a perimeter of " << length
      << " m)";
    return s.str();
  }
  return "";
}

std::unique_ptr<OGRGeometry> ToOgr(const Polygon& polygon) {
  auto p = std::make_unique<OGRPolygon>();
  p->addRingDirectly(ToOgrRing(polygon.outer).release());
  for (const Ring& h : polygon.holes) p->addRingDirectly(ToOgrRing(h).release());
  return p;
}

std::unique_ptr<OGRGeometry> ToOgr(const std::vector<Polygon>& polygons) {
  auto m = std::make_unique<OGRMultiPolygon>();
  for (const Polygon& p : polygons) m->addGeometryDirectly(ToOgr(p).release());
  return m;
}

std::vector<Polygon> PolygonsOf(const OGRGeometry& geometry) {
  std::vector<Polygon> out;
  CollectPolygons(geometry, &out);
  return out;
}

std::vector<Polygon> Intersection(const std::vector<Polygon>& a,
                                  const std::vector<Polygon>& b) {
  return Boolean(
      a, b, [](const OGRGeometry& x, const OGRGeometry& y) {
        return x.Intersection(&y);
      },
      "intersection");
}

std::vector<Polygon> Difference(const std::vector<Polygon>& a,
                                const std::vector<Polygon>& b) {
  return Boolean(
      a, b, [](const OGRGeometry& x, const OGRGeometry& y) {
        return x.Difference(&y);
      },
      "difference");
}

std::vector<Polygon> Union(const std::vector<Polygon>& a,
                           const std::vector<Polygon>& b) {
  return Boolean(
      a, b, [](const OGRGeometry& x, const OGRGeometry& y) {
        return x.Union(&y);
      },
      "union");
}

std::vector<Polygon> UnionAll(const std::vector<Polygon>& polygons) {
  if (polygons.empty()) return {};
  auto all = ToOgr(polygons);  // a multipolygon, possibly touching parts
  std::unique_ptr<OGRGeometry> u(all->UnionCascaded());
  if (!u) throw Error(ErrorSource::kGeodesy, "polygon union failed (is GDAL built with GEOS?)", ExitCode::kStageFailed);
  return PolygonsOf(*u);
}

double AreaM2(const std::vector<Polygon>& polygons) {
  double a = 0.0;
  for (const Polygon& p : polygons) a += p.AreaM2();
  return a;
}

}  // namespace fleetmap::mission
