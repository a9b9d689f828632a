// No-fly zone growth benchmark (issue 36, class 5): `fleetmap plan` of the
// 340 x 220 m test square round one zone of 100 to 20 000 vertices (a
// digitised pond, its shore wobbling), and round 2 000 overlapping small
// zones. Before the zones were simplified for the detours, planning grew
// as the cube of the vertices (500 took 132 s); the target is about
// n log n, and 20 000 vertices in under 5 s.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_table.h"
#include "pipeline/cli.h"

namespace fs = std::filesystem;

namespace {

const char* kMission = R"(name: zones
field:
  boundary:
    - [40.1890, -3.4840]
    - [40.1890, -3.4800]
    - [40.1910, -3.4800]
    - [40.1910, -3.4840]
  no_fly:
ZONES  sites:
    - {name: base, position: [40.1889, -3.4841]}
fleet:
  - {id: a, platform: hummingbird, altitude_m: 20, speed_mps: 5, takeoff: base, batteries: 3}
grid:
  front_overlap: 0.6
  side_overlap: 0.4
)";

std::string Zone(const std::string& name, const std::vector<std::pair<double, double>>& ring) {
  std::ostringstream z;
  z.precision(9);
  z << "    - name: " << name << "\n      boundary: [";
  for (size_t i = 0; i < ring.size(); ++i) {
    z << (i ? ", " : "") << "[" << ring[i].first << ", " << ring[i].second << "]";
  }
  z << "]\n";
  return z.str();
}

// A pond of about 45 m radius in the square's middle, its shore in seven
// lobes with a fine wobble, as `n` vertices.
std::string Pond(int n) {
  std::vector<std::pair<double, double>> ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const double r = 1 + 0.3 * std::sin(7 * a) + 0.01 * std::sin(301 * a);
    ring.push_back({40.1900 + 0.0004 * r * std::sin(a), -3.4820 + 0.0005 * r * std::cos(a)});
  }
  return Zone("pond", ring);
}

// `n` small squares (posts, trees) overlapping along a diagonal: the
// validation merges them into one zone of many vertices.
std::string OverlappingSquares(int n) {
  std::string zones;
  for (int k = 0; k < n; ++k) {
    const double lat = 40.1895 + 0.001 * k / n, lon = -3.4830 + 0.002 * k / n;
    const double s = 0.00002;
    zones += Zone("z" + std::to_string(k),
                  {{lat, lon}, {lat, lon + 2 * s}, {lat + s, lon + 2 * s}, {lat + s, lon}});
  }
  return zones;
}

// Seconds `fleetmap plan` takes on the mission with `zones`, and its exit code.
double Plan(const fs::path& dir, const std::string& name, const std::string& zones, int* code) {
  std::string text = kMission;
  text.replace(text.find("ZONES"), 5, zones);
  const fs::path mission = dir / (name + ".yaml");
  std::ofstream(mission) << text;
  const std::string out = (dir / ("out_" + name)).string();
  const std::vector<std::string> args = {"fleetmap", "plan", mission.string(), "-o", out};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  std::ostringstream log, err;
  const auto t0 = std::chrono::steady_clock::now();
  *code = fleetmap::pipeline::RunCli(static_cast<int>(argv.size()), argv.data(), log, err);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (*code != 0) std::fprintf(stderr, "%s: %s", name.c_str(), err.str().c_str());
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::vector<int> sizes = {100, 300, 1000, 3000, 10000, 20000};
  if (argc > 1) sizes = {std::atoi(argv[1])};
  const fs::path dir = fs::temp_directory_path() / "fleetmap_bench_zones";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::printf("%-34s %8s  %s\n", "case", "plan_s", "growth exponent from the row above");
  double last_s = 0;
  int last_n = 0;
  for (const int n : sizes) {
    int code = 0;
    const double s = Plan(dir, "pond" + std::to_string(n), Pond(n), &code);
    const std::string exponent =
        last_n ? fleetmap::bench::Format("%.2f", std::log(s / last_s) / std::log(double(n) / last_n)) : "";
    std::printf("%-34s %8.2f  %s%s\n", ("zone of " + std::to_string(n) + " vertices").c_str(), s,
                exponent.c_str(), code ? "  (failed)" : "");
    last_s = s;
    last_n = n;
  }
  fleetmap::bench::TableRow("zones", "plan round a 20000-vertex zone",
                            fleetmap::bench::Format("%.2f s", last_s), "5 s (target)",
                            fleetmap::bench::Format("%.2f", last_s / 5));
  int code = 0;
  const double merged = Plan(dir, "overlapping", OverlappingSquares(2000), &code);
  std::printf("%-34s %8.2f  %s\n", "2000 overlapping zones", merged, code ? "(failed)" : "");
  fleetmap::bench::TableRow("zones", "plan round 2000 overlapping zones",
                            fleetmap::bench::Format("%.2f s", merged), "5 s (target)",
                            fleetmap::bench::Format("%.2f", merged / 5));
  fs::remove_all(dir);
  return 0;
}
