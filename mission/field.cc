#include "mission/field.h"

#include <ogr_geometry.h>

#include <cmath>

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
  for (const NoFlyZone& z : no_fly) {
    const std::string why = RingProblem(z.ring);
    if (!why.empty()) {
      problems.push_back("no-fly zone '" + z.name + "' " + why);
      continue;
    }
    auto zone = ToOgr(Polygon{z.ring, {}});
    if (!field->Intersects(zone.get())) {
      problems.push_back("no-fly zone '" + z.name +
                         "' lies outside the field boundary");
    }
  }
  if (problems.empty() && NetAreaM2() < 1.0) {
    problems.push_back("no-fly zones cover the whole field: nothing to fly");
  }
  return problems;
}

const Site* Field::FindSite(const std::string& site_name) const {
  for (const Site& s : sites) {
    if (s.name == site_name) return &s;
  }
  return nullptr;
}

}  // namespace fleetmap::mission
