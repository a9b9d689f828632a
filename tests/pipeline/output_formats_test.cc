// Issue 17: fleetmap's outputs as the tools that users open them in read
// them (RFC 7946 GeoJSON, KML, QGroundControl, OpenDroneMap).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <unistd.h>

#include "tests/support/rings.h"
#include "tests/test_util.h"

namespace fleetmap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_util::ExpectRightHanded;
using testing_util::FreshDir;
using testing_util::LonLatSignedArea;
using testing_util::ReadFile;
using testing_util::RunFleetmap;
using testing_util::SourcePath;

// La Mancha: five shares, one of them round the pond (a hole), a no-fly
// zone, and sorties with their own .plan files.
class LaManchaPlan : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new fs::path(fs::path(::testing::TempDir()) /
                        ("fleetmap_lamancha_plan_" + std::to_string(::getpid())));
    fs::remove_all(*out_);
    const auto r = RunFleetmap({"plan", SourcePath("datasets/lamancha_large/mission.yaml"), "-o",
                                out_->string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*out_);
    delete out_;
  }
  static fs::path* out_;
};
fs::path* LaManchaPlan::out_ = nullptr;

TEST_F(LaManchaPlan, PartitionRingsAreRightHandedAsRfc7946Asks) {
  const json partition = json::parse(ReadFile(*out_ / "plan" / "partition.geojson"));
  int holes = 0;
  for (const json& f : partition["features"]) {
    for (const json& p : f["geometry"]["coordinates"]) holes += static_cast<int>(p.size()) - 1;
  }
  EXPECT_GE(holes, 1) << "La Mancha's pond should make a hole";
  EXPECT_GE(ExpectRightHanded(partition, "partition.geojson"), 6);
  // GDAL's RFC 7946 writer rewinds what runs the wrong way: it must find
  // nothing to rewind.
  const fs::path rfc = FreshDir("lamancha_rfc7946") / "partition.geojson";
  const std::string cmd = "ogr2ogr -f GeoJSON -lco RFC7946=YES " + rfc.string() + " " +
                          (*out_ / "plan" / "partition.geojson").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const json rewound = json::parse(ReadFile(rfc));
  ASSERT_EQ(rewound["features"].size(), partition["features"].size());
  for (size_t i = 0; i < partition["features"].size(); ++i) {
    const json& a = partition["features"][i]["geometry"]["coordinates"];
    // GDAL writes a MultiPolygon of one part as a Polygon.
    const json& g = rewound["features"][i]["geometry"];
    const json b = g["type"] == "Polygon" ? json::array({g["coordinates"]}) : g["coordinates"];
    ASSERT_EQ(a.size(), b.size());
    for (size_t p = 0; p < a.size(); ++p) {
      for (size_t r = 0; r < a[p].size(); ++r) {
        EXPECT_NEAR(a[p][r][1][0].get<double>(), b[p][r][1][0].get<double>(), 1e-7)
            << "ogr2ogr reversed ring " << r << " of feature " << i;
      }
    }
  }
}

TEST_F(LaManchaPlan, KmlRingsAreRightHanded) {
  const std::string kml = ReadFile(*out_ / "plan" / "mission.kml");
  const std::regex ring("<(outer|inner)BoundaryIs><LinearRing><coordinates>([^<]*)</coordinates>");
  int outer = 0, inner = 0;
  for (auto it = std::sregex_iterator(kml.begin(), kml.end(), ring); it != std::sregex_iterator();
       ++it) {
    std::vector<std::pair<double, double>> points;
    std::istringstream in((*it)[2].str());
    for (std::string p; in >> p;) {
      double lon = 0, lat = 0, alt = 0;
      ASSERT_EQ(std::sscanf(p.c_str(), "%lf,%lf,%lf", &lon, &lat, &alt), 3) << p;
      points.push_back({lon, lat});
    }
    const bool is_outer = (*it)[1] == "outer";
    (is_outer ? outer : inner)++;
    if (is_outer) {
      EXPECT_GT(LonLatSignedArea(points), 0.0) << "an outer ring of mission.kml runs clockwise";
    } else {
      EXPECT_LT(LonLatSignedArea(points), 0.0) << "a hole of mission.kml runs counter-clockwise";
    }
  }
  EXPECT_GE(outer, 5);
  EXPECT_GE(inner, 1);
}

TEST_F(LaManchaPlan, GeofenceAndNoFlyPolygonsRunCounterClockwise) {
  int exclusions = 0, plans = 0;
  for (const auto& e : fs::directory_iterator(*out_ / "plan")) {
    if (e.path().extension() != ".plan") continue;
    ++plans;
    const json plan = json::parse(ReadFile(e.path()));
    for (const json& p : plan["geoFence"]["polygons"]) {
      std::vector<std::pair<double, double>> ring;  // the .plan holds [lat, lon]
      for (const json& c : p["polygon"]) ring.push_back({c[1].get<double>(), c[0].get<double>()});
      EXPECT_GT(LonLatSignedArea(ring), 0.0) << e.path().filename() << " inclusion "
                                             << p["inclusion"];
      exclusions += p["inclusion"].get<bool>() ? 0 : 1;
    }
  }
  EXPECT_GE(plans, 5);
  EXPECT_GE(exclusions, plans);
}

// RFC 7946 positions carry heights above the WGS84 ellipsoid: the field's
// elevation above sea level, plus the height above take-off, plus EGM96's
// geoid height, as GDAL (PROJ) converts it.
TEST_F(LaManchaPlan, PathHeightsAreAboveTheEllipsoidByTheEgm96Geoid) {
  const json paths = json::parse(ReadFile(*out_ / "plan" / "paths.geojson"));
  ASSERT_FALSE(paths["features"].empty());
  for (const json& f : paths["features"]) {
    const json& coords = f["geometry"]["coordinates"];
    const json& relative = f["properties"]["altitudes_above_takeoff_m"];
    ASSERT_EQ(coords.size(), relative.size());
    const double ground_m = f["properties"]["ground_elevation_m"].get<double>();
    // The first survey waypoint (after the take-off's), through gdaltransform.
    const json& c = coords[1];
    const fs::path dir = FreshDir("gdaltransform");
    const std::string cmd = "echo '" + c[0].dump() + " " + c[1].dump() + " " +
                            std::to_string(ground_m + relative[1].get<double>()) +
                            "' | gdaltransform -s_srs EPSG:4326+5773 -t_srs EPSG:4979 > " +
                            (dir / "h.txt").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    double lon = 0, lat = 0, h = 0;
    std::istringstream(ReadFile(dir / "h.txt")) >> lon >> lat >> h;
    EXPECT_NEAR(c[2].get<double>(), h, 0.01) << f["properties"]["vehicle"];
    EXPECT_GT(std::abs(c[2].get<double>() - ground_m - relative[1].get<double>()), 10.0)
        << "the geoid height in Spain is about 50 m";
  }
}

}  // namespace
}  // namespace fleetmap
