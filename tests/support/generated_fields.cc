#include "tests/support/generated_fields.h"

#include <cmath>
#include <numbers>
#include <random>

namespace fleetmap::testing_support {

using mission::Ring;
using mission::Utm;

Ring Rect(double w, double h, const Utm& c) {
  return {c + Utm(-w / 2, -h / 2), c + Utm(w / 2, -h / 2), c + Utm(w / 2, h / 2),
          c + Utm(-w / 2, h / 2)};
}

mission::Vehicle MakeVehicle(const std::string& id, const std::string& platform,
                             const Utm& start, const mission::GeoFrame& frame) {
  mission::Vehicle v;
  v.id = id;
  v.platform = mission::BuiltinPlatforms().at(platform);
  v.altitude_m = 30.0;
  v.speed_mps = 5.0;
  // Two packs, as survey crews carry: one covers about 5 ha at 30 m, and
  // the generated fields reach 10 ha.
  v.batteries = 2;
  v.takeoff = {id + "_home", frame.ToLatLon(start), start};
  v.landing = v.takeoff;
  return v;
}

mission::Mission MakeMission(Ring boundary, std::vector<Ring> holes) {
  mission::Mission m;
  m.name = "generated";
  m.frame = mission::GeoFrame::ForZone(30, true);
  m.field.boundary = std::move(boundary);
  for (size_t i = 0; i < holes.size(); ++i) {
    m.field.no_fly.push_back({"hole" + std::to_string(i), holes[i]});
  }
  return m;
}

mission::Mission RandomMission(int seed, int* kind_out, int agents) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int kind = seed % 3;
  *kind_out = kind;
  const int n = 6 + static_cast<int>(u(rng) * 10);
  const double radius = 120.0 + 120.0 * u(rng);
  Ring ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.3 * u(rng)) / n;
    const double r = kind == 1 ? radius * (0.45 + 0.55 * u(rng)) : radius;
    ring.push_back(kCentre + Utm(r * std::cos(a), 0.7 * r * std::sin(a)));
  }
  std::vector<Ring> holes;
  if (kind == 2) {
    holes.push_back(Rect(radius * 0.3, radius * 0.2, kCentre + Utm(radius * 0.2, 0)));
  }
  mission::Mission m = MakeMission(ring, holes);
  const int count = agents > 0 ? agents : 2 + seed % 6;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * std::numbers::pi * u(rng);
    const Utm start =
        kCentre + Utm(1.1 * radius * std::cos(a), 0.8 * radius * std::sin(a));
    m.fleet.push_back(MakeVehicle("v" + std::to_string(i),
                                  i % 2 ? "ar100" : "hummingbird", start, m.frame));
  }
  return m;
}

}  // namespace fleetmap::testing_support
