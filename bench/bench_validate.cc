// Validation benchmark (issue 14): `fleetmap validate` of a field with a
// million boundary vertices, and of a field with ten thousand no-fly zones,
// each from a GeoJSON file as a GIS would write it. Prints one table; the
// target is under 5 s each on 2 cores.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "bench/bench_table.h"
#include "core/error.h"
#include "pipeline/config/config.h"

namespace fs = std::filesystem;

namespace {

// A field near Belmonte: lat/lon of a point `east_m`, `north_m` from it.
std::string Position(double east_m, double north_m) {
  const double lat = 40.19 + north_m / 111320.0;
  const double lon = -3.48 + east_m / (111320.0 * std::cos(40.19 * std::numbers::pi / 180));
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.9f, %.9f]", lon, lat);
  return buf;
}

std::string Feature(const std::string& role, const std::string& ring) {
  return R"({"type": "Feature", "properties": {"role": ")" + role +
         R"("}, "geometry": {"type": "Polygon", "coordinates": [[)" + ring + "]]}}";
}

// A boundary as digitised by hand: a 1 km circle, its radius wobbling by a
// few metres, with `n` vertices.
std::string WobblyCircle(int n) {
  std::ostringstream ring;
  for (int i = 0; i <= n; ++i) {
    const double a = 2 * std::numbers::pi * (i % n) / n;
    const double r = 1000 + 3 * std::sin(37 * a) + 2 * std::sin(301 * a);
    ring << (i ? ", " : "") << Position(r * std::cos(a), r * std::sin(a));
  }
  return ring.str();
}

std::string Square(double x, double y, double side) {
  return Position(x, y) + ", " + Position(x + side, y) + ", " + Position(x + side, y + side) +
         ", " + Position(x, y + side) + ", " + Position(x, y);
}

// A 5 x 5 km field with `n` small zones (trees, posts, wells) on a grid.
std::string ManyZones(int n) {
  std::string features = Feature("boundary", Square(0, 0, 5000));
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int k = 0; k < n; ++k) {
    const double x = 100 + (k % side) * 4800.0 / side, y = 100 + (k / side) * 4800.0 / side;
    features += ",\n" + Feature("no_fly", Square(x, y, 10));
  }
  return features;
}

double Validate(const fs::path& dir, const std::string& name, const std::string& features,
                std::string* result) {
  const fs::path field = dir / (name + ".geojson");
  std::ofstream(field) << R"({"type": "FeatureCollection", "features": [)" << features << "]}\n";
  const fs::path mission = dir / (name + ".yaml");
  std::ofstream(mission) << "name: " << name << "\nfield:\n  file: " << field.filename().string()
                         << "\n  sites:\n    - {name: base, position: [40.19, -3.48]}\n"
                            "fleet:\n  - {id: a, platform: hummingbird, takeoff: base}\n";
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const fleetmap::pipeline::Config c = fleetmap::pipeline::LoadConfig(mission);
    *result = "valid, " + std::to_string(c.mission.field.boundary.size()) + " vertices, " +
              std::to_string(c.mission.field.no_fly.size()) + " zones";
  } catch (const fleetmap::Error& e) {
    *result = std::string("error: ") + std::string(e.what()).substr(0, 120);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int vertices = argc > 1 ? std::atoi(argv[1]) : 1000000;
  const int zones = argc > 2 ? std::atoi(argv[2]) : 10000;
  const fs::path dir = fs::temp_directory_path() / "fleetmap_bench_validate";
  fs::create_directories(dir);
  std::printf("%-34s %10s  %s\n", "case", "validate_s", "result");
  std::string result;
  const double t1 = Validate(dir, "vertices", Feature("boundary", WobblyCircle(vertices)), &result);
  std::printf("%-34s %10.2f  %s\n", ("field of " + std::to_string(vertices) + " vertices").c_str(),
              t1, result.c_str());
  fleetmap::bench::TableRow("validation", std::to_string(vertices) + "-vertex field",
                            fleetmap::bench::Format("%.2f s", t1), "5 s (target)",
                            fleetmap::bench::Format("%.2f", t1 / 5));
  const double t2 = Validate(dir, "zones", ManyZones(zones), &result);
  std::printf("%-34s %10.2f  %s\n", (std::to_string(zones) + " no-fly zones").c_str(), t2,
              result.c_str());
  fleetmap::bench::TableRow("validation", std::to_string(zones) + " no-fly zones",
                            fleetmap::bench::Format("%.2f s", t2), "5 s (target)",
                            fleetmap::bench::Format("%.2f", t2 / 5));
  fs::remove_all(dir);
  return 0;
}
