#include "mission/field.h"

#include <ogr_api.h>
#include <ogr_geometry.h>

#include <cmath>

#include <algorithm>
#include <numeric>

#include "core/text_format.h"
#include "core/union_find.h"

namespace fleetmap::mission {

double Field::GrossAreaM2() const { return std::abs(SignedAreaM2(boundary)); }

std::vector<Polygon> Field::Flyable() const {
  std::vector<Polygon> field{Polygon{boundary, {}}};
  if (no_fly.empty()) return field;
  std::vector<Polygon> zones;
  for (const NoFlyZone& z : no_fly) zones.push_back(Polygon{z.ring, {}});
  return Difference(field, zones);
}

double Field::NetAreaM2() const { return AreaM2(Flyable()); }

double Field::PerimeterM() const { return RingLengthM(boundary); }

std::vector<std::string> Field::Problems() const {
  std::vector<std::string> problems;
  const std::string outer = RingProblem(boundary);
  if (!outer.empty()) {
    problems.push_back("field boundary " + outer);
    return problems;
  }
  auto field = ToOgr(Polygon{boundary, {}});
  // Prepared once, so that each zone's test does not walk the whole
  // boundary again (a 10 000-zone field).
  const OGRPreparedGeometryH prepared = OGRCreatePreparedGeometry(OGRGeometry::ToHandle(field.get()));
  for (const NoFlyZone& z : no_fly) {
    const std::string why = RingProblem(z.ring);
    if (!why.empty()) {
      problems.push_back("no-fly zone '" + z.name + "' " + why);
      continue;
    }
    auto zone = ToOgr(Polygon{z.ring, {}});
    const bool inside = prepared ? OGRPreparedGeometryIntersects(
                                       prepared, OGRGeometry::ToHandle(zone.get()))
                                 : field->Intersects(zone.get());
    if (!inside) {
      problems.push_back("no-fly zone '" + z.name + "' lies outside the field boundary");
    }
  }
  if (prepared) OGRDestroyPreparedGeometry(prepared);
  if (!problems.empty()) return problems;
  const double net_m2 = NetAreaM2();
  if (no_fly.empty() && net_m2 < 100.0) {
    problems.push_back("the field is " + Fixed(GrossAreaM2(), 1) +
                       " m^2: too small to survey (are the coordinates in the right order, "
                       "[lat, lon]?)");
  } else if (net_m2 < 1.0) {
    problems.push_back("no-fly zones cover the whole field: nothing to fly");
  }
  return problems;
}

std::vector<NoFlyZone> MergeOverlappingZones(const std::vector<NoFlyZone>& zones,
                                             std::vector<std::string>* merged) {
  const int n = static_cast<int>(zones.size());
  std::vector<Box> box(n);
  for (int i = 0; i < n; ++i) box[i] = BoundsOf(zones[i].ring);
  // Sweep over x: only zones whose bounds overlap are tested (GEOS).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return box[a].min.x() < box[b].min.x(); });
  UnionFind groups(n);
  std::vector<std::unique_ptr<OGRGeometry>> geometry(n);
  auto geom = [&](int i) -> OGRGeometry* {
    if (!geometry[i]) geometry[i] = ToOgr(Polygon{zones[i].ring, {}});
    return geometry[i].get();
  };
  std::vector<int> active;
  bool any = false;
  for (int i : order) {
    std::erase_if(active, [&](int a) { return box[a].max.x() < box[i].min.x(); });
    for (int a : active) {
      if (box[a].max.y() < box[i].min.y() || box[i].max.y() < box[a].min.y()) continue;
      if (groups.Find(a) != groups.Find(i) && geom(a)->Intersects(geom(i))) {
        groups.Join(a, i);
        any = true;
      }
    }
    active.push_back(i);
  }
  if (!any) return zones;
  std::vector<std::vector<int>> members(n);
  for (int i = 0; i < n; ++i) members[groups.Find(i)].push_back(i);
  std::vector<NoFlyZone> out;
  for (int i = 0; i < n; ++i) {
    const std::vector<int>& group = members[groups.Find(i)];
    if (group.front() != i) continue;  // each group once, where its first zone stood
    if (group.size() == 1) {
      out.push_back(zones[i]);
      continue;
    }
    std::vector<Polygon> parts;
    std::string name;
    for (int k : group) {
      parts.push_back(Polygon{zones[k].ring, {}});
      name += (name.empty() ? "" : " + ") + zones[k].name;
    }
    for (const Polygon& p : UnionAll(parts)) out.push_back({name, p.outer});
    if (merged) {
      merged->push_back("no-fly zones " + name + " overlap and are flown round as one");
    }
  }
  return out;
}

const Site* Field::FindSite(const std::string& site_name) const {
  for (const Site& s : sites) {
    if (s.name == site_name) return &s;
  }
  return nullptr;
}

}  // namespace fleetmap::mission
