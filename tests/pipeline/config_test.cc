#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <ogrsf_frmts.h>

#include <regex>

#include "control_sim/battery.h"
#include "control_sim/controller.h"
#include "pipeline/config/config.h"
#include "pipeline/config/diagnostics.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

using testing_util::FreshDir;
using testing_util::RunFleetmap;
using testing_util::WriteFile;
using testing_util::kValid;
using testing_util::Replace;

/// Runs `fleetmap validate` on `yaml` and checks exit code 2 and that stderr
/// names the file, the line and contains `expected`.
::testing::AssertionResult FailsWith(const std::string& yaml,
                                     const std::string& expected, int line) {
  const auto dir = FreshDir("config");
  const auto file = WriteFile(dir / "mission.yaml", yaml);
  auto r = RunFleetmap({"validate", file.string()});
  if (r.exit_code != 2) {
    return ::testing::AssertionFailure()
           << "exit code " << r.exit_code << ", stderr: " << r.err;
  }
  if (r.err.find(expected) == std::string::npos) {
    return ::testing::AssertionFailure()
           << "stderr lacks '" << expected << "': " << r.err;
  }
  const std::string where = file.string() + ":" + std::to_string(line) + ":";
  if (line > 0 && r.err.find(where) == std::string::npos) {
    return ::testing::AssertionFailure()
           << "stderr lacks '" << where << "': " << r.err;
  }
  if (!r.out.empty()) {
    return ::testing::AssertionFailure() << "wrote to stdout: " << r.out;
  }
  return ::testing::AssertionSuccess();
}

TEST(Config, ValidMissionLoads) {
  const auto dir = FreshDir("valid");
  Config c = LoadConfig(WriteFile(dir / "m.yaml", kValid));
  EXPECT_EQ(c.mission.name, "square");
  ASSERT_EQ(c.mission.fleet.size(), 1u);
  EXPECT_EQ(c.mission.fleet[0].takeoff.name, "base");
  EXPECT_EQ(c.mission.fleet[0].landing.name, "base");
  EXPECT_EQ(c.mission.frame.epsg(), 32630);
  EXPECT_EQ(c.mission.field.no_fly.size(), 1u);
  // 0.004 deg lon x 0.002 deg lat at 40.19 N: about 340.7 x 222.1 m.
  EXPECT_NEAR(c.mission.field.GrossAreaM2(), 340.7 * 222.1, 400.0);
  EXPECT_DOUBLE_EQ(c.grid.front_overlap, 0.6);
}

TEST(Config, UnknownKeySuggestsTheRightOne) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "altitude_m: 20", "altitud_m: 20"),
                        "fleet[0].altitud_m: unknown key (did you mean "
                        "'altitude_m'?)",
                        16));
}

TEST(Config, WrongTypeIsReported) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "speed_mps: 5", "speed_mps: fast"),
                        "fleet[0].speed_mps: expected a number, got 'fast'",
                        17));
}

TEST(Config, AnUnknownCoverageObjectiveIsReported) {
  const std::string yaml = std::string(kValid) + "coverage:\n  objective: fewest\n";
  const int line = static_cast<int>(std::count(yaml.begin(), yaml.end(), '\n'));
  EXPECT_TRUE(FailsWith(yaml, "coverage.objective: expected one of flight_time, turns, got 'fewest'",
                        line));
}

TEST(Config, MissingRequiredKeyIsReported) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "  - id: a\n", "  - name: a\n"),
                        "fleet[0].id: required key is missing", 0));
}

TEST(Config, NegativeAltitudeIsReported) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "altitude_m: 20", "altitude_m: -5"),
                        "fleet[0].altitude_m: expected a number (0, 500], got -5",
                        16));
}

TEST(Config, FieldOfViewOf180DegreesIsReported) {
  const std::string yaml =
      std::string(kValid) +
      "cameras:\n  wide:\n    focal_length_mm: 4\n    hfov_deg: 180\n";
  EXPECT_TRUE(FailsWith(yaml, "cameras.wide.hfov_deg: expected a number (0, 150], got 180", 26));
}

TEST(Config, OverlapOfOneIsReported) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "side_overlap: 0.4", "side_overlap: 1"),
                        "grid.side_overlap: expected a number [0, 1), got 1",
                        22));
}

TEST(Config, TruthGsdIsANumberOrAuto) {
  const auto dir = FreshDir("truth_gsd");
  const auto load = [&](const std::string& value) {
    return LoadConfig(WriteFile(dir / "mission.yaml",
                                std::string(kValid) + "imaging: {truth_gsd_m: " + value + "}\n"));
  };
  EXPECT_FALSE(load("auto").imaging.truth_gsd_m.has_value());
  EXPECT_EQ(load("0.02").imaging.truth_gsd_m, 0.02);
  EXPECT_TRUE(FailsWith(std::string(kValid) + "imaging: {truth_gsd_m: fine}\n",
                        "imaging.truth_gsd_m: expected a number [0.001, 1] or auto, got 'fine'", 23));
}

// Every controller of Table A.1's ablation can be chosen in a mission file
// (issue 18: pid_ff and backstepping were listed but then refused).
TEST(Config, EveryControllerOfTheAblationLoads) {
  const auto dir = FreshDir("controllers");
  for (const std::string& name : control_sim::ControllerNames()) {
    const Config c = LoadConfig(WriteFile(
        dir / "mission.yaml", std::string(kValid) + "simulation: {controller: " + name + "}\n"));
    EXPECT_EQ(c.simulation.controller, name);
  }
  EXPECT_TRUE(FailsWith(std::string(kValid) + "simulation: {controller: lqr}\n",
                        "simulation.controller", 23));
}

TEST(Config, AnAttitudeRateAboveThePhysicsRateIsReported) {
  EXPECT_TRUE(FailsWith(std::string(kValid) + "simulation: {attitude_rate_hz: 1000}\n",
                        "attitude_rate_hz must be in [0, physics_rate_hz]", 23));
}

// Issue 18: gamma at or above alpha makes every counter-offer worthless.
TEST(Config, AGammaNotBelowAlphaIsReported) {
  EXPECT_TRUE(FailsWith(std::string(kValid) + "negotiation: {gamma: 2}\n",
                        "negotiation: gamma (2) must be below alpha (1)", 23));
}

TEST(Config, NanIsReported) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "front_overlap: 0.6", "front_overlap: .nan"),
                        "grid.front_overlap: expected a finite number, got '.nan'",
                        21));
}

TEST(Config, PolygonWithTwoVerticesIsReported) {
  std::string yaml = Replace(kValid, "    - [40.1910, -3.4800]\n", "");
  yaml = Replace(yaml, "    - [40.1910, -3.4840]\n", "");
  EXPECT_TRUE(FailsWith(yaml, "field.boundary: the field boundary has 2 distinct "
                              "vertices; a polygon needs at least 3",
                        4));
}

TEST(Config, SelfIntersectingPolygonIsReported) {
  // Swap two vertices: the ring becomes a bow tie.
  std::string yaml = Replace(kValid, "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n",
                             "    - [40.1910, -3.4840]\n    - [40.1910, -3.4800]\n");
  EXPECT_TRUE(FailsWith(yaml, "the field boundary is self-intersecting", 4));
}

TEST(Config, ZeroAreaPolygonIsReported) {
  std::string yaml = Replace(kValid, "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n",
                             "    - [40.1890, -3.4820]\n");
  EXPECT_TRUE(FailsWith(yaml, "the field boundary has zero area", 4));
}

TEST(Config, NoFlyZoneOutsideTheFieldIsReported) {
  std::string yaml = Replace(kValid, "[[40.1900, -3.4830], [40.1900, -3.4829], [40.1901, -3.4829]]",
                             "[[40.2000, -3.4830], [40.2000, -3.4829], [40.2001, -3.4829]]");
  EXPECT_TRUE(FailsWith(yaml, "no-fly zone 'well' lies outside the field boundary", 3));
}

TEST(Config, MissingFieldFileIsReported) {
  std::string yaml = Replace(kValid, "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
                                     "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n",
                             "  file: nowhere.geojson\n");
  EXPECT_TRUE(FailsWith(yaml, "nowhere.geojson: field file does not exist", 3));
}

TEST(Config, FieldFileWithoutPolygonIsReported) {
  const auto dir = FreshDir("nopoly");
  WriteFile(dir / "points.geojson",
            R"({"type":"FeatureCollection","features":[{"type":"Feature",
               "properties":{"name":"x"},"geometry":{"type":"Point",
               "coordinates":[-3.48,40.19]}}]})");
  std::string yaml = Replace(kValid, "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
                                     "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n",
                             "  file: " + (dir / "points.geojson").string() + "\n");
  EXPECT_TRUE(FailsWith(yaml, "points.geojson: holds no polygon", 3));
}

TEST(Config, MalformedYamlIsReported) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "grid:\n", "grid: [\n"), "malformed YAML", 0));
}

TEST(Config, UnknownSiteSuggestsTheRightOne) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "takeoff: base", "takeoff: bse"),
                        "no site named 'bse' in field.sites (did you mean 'base'?)", 0));
}

TEST(Config, SpeedAboveThePlatformMaximumIsReported) {
  EXPECT_TRUE(FailsWith(Replace(kValid, "speed_mps: 5", "speed_mps: 20"),
                        "exceeds the hummingbird's maximum", 17));
}

// Issue 36, class 9: a wind beyond what the platform can hold was valid,
// and the simulation ended "controller diverged... check simulation.gains".
TEST(Config, AWindBeyondWhatThePlatformCanFlyIsReportedAtValidate) {
  const std::string windy = std::string(kValid) + "simulation:\n  wind:\n    speed_mps: 60\n";
  const int line = static_cast<int>(std::count(windy.begin(), windy.end(), '\n'));
  EXPECT_TRUE(FailsWith(windy,
                        "simulation.wind.speed_mps: a wind of 60.0 m/s at 6 m is beyond what a "
                        "(hummingbird) can fly: it blows 74.6 m/s at its 20 m; making its 5.0 m/s "
                        "into it takes 79.6 m/s of airspeed, and at its 35-degree tilt limit it "
                        "holds 46.7 m/s (its rated wind load is 8.0 m/s)",
                        line));
  // Above the rated wind load but within what it holds (41.5 m/s aloft on
  // the square from 40 m flew; 45.7 m/s diverged): flown, with a warning.
  const auto dir = FreshDir("windy");
  EXPECT_NO_THROW(LoadConfig(WriteFile(dir / "m.yaml", Replace(windy, "speed_mps: 60", "speed_mps: 30"))));
}

TEST(Config, ReportsEveryProblemInOnePass) {
  std::string yaml = Replace(kValid, "speed_mps: 5", "speed_mps: -1");
  yaml = Replace(yaml, "side_overlap: 0.4", "side_overlap: 2");
  const auto dir = FreshDir("multi");
  try {
    LoadConfig(WriteFile(dir / "m.yaml", yaml));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.diagnostics().size(), 2u) << e.what();
    EXPECT_EQ(e.exit_code(), 2);
  }
}

TEST(Config, ReadsGeoPackageFields) {
  GDALAllRegister();
  const auto dir = FreshDir("gpkg");
  const std::string path = (dir / "field.gpkg").string();
  {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
    ASSERT_NE(drv, nullptr);
    std::unique_ptr<GDALDataset> ds(
        drv->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference wgs84;
    wgs84.importFromEPSG(4326);
    OGRLayer* l = ds->CreateLayer("field", &wgs84, wkbPolygon, nullptr);
    OGRFieldDefn name("name", OFTString);
    l->CreateField(&name);
    OGRFeature f(l->GetLayerDefn());
    f.SetField("name", "plot");
    OGRGeometry* g = nullptr;
    OGRGeometryFactory::createFromWkt(
        "POLYGON((-3.484 40.189,-3.480 40.189,-3.480 40.191,-3.484 40.191,"
        "-3.484 40.189),(-3.483 40.190,-3.4829 40.190,-3.4829 40.1901,"
        "-3.483 40.190))",
        &wgs84, &g);
    f.SetGeometryDirectly(g);
    ASSERT_EQ(l->CreateFeature(&f), OGRERR_NONE);
  }
  std::string yaml = Replace(kValid, "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
                                     "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n",
                             "  file: field.gpkg\n");
  Config c = LoadConfig(WriteFile(dir / "m.yaml", yaml));
  EXPECT_NEAR(c.mission.field.GrossAreaM2(), 340.7 * 222.1, 400.0);
  // The polygon's hole and the YAML's well are the same triangle: one zone.
  ASSERT_EQ(c.mission.field.no_fly.size(), 1u);
  EXPECT_EQ(c.mission.field.no_fly[0].name, "hole 1 + well");
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("overlap and are flown round as one"), std::string::npos);
}

// A farm's Shapefile in UTM with two fields and a pond in one of them.
TEST(Config, AShapefileWithSeveralFieldsNeedsFieldFeature) {
  GDALAllRegister();
  const auto dir = FreshDir("shp");
  {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("ESRI Shapefile");
    ASSERT_NE(drv, nullptr);
    std::unique_ptr<GDALDataset> ds(
        drv->Create((dir / "farm.shp").string().c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference wgs84, utm;
    wgs84.importFromEPSG(4326);
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    utm.importFromEPSG(32630);
    OGRLayer* l = ds->CreateLayer("farm", &utm, wkbPolygon, nullptr);
    OGRFieldDefn name("name", OFTString);
    l->CreateField(&name);
    auto add = [&](const char* n, const char* wkt) {
      OGRFeature f(l->GetLayerDefn());
      f.SetField("name", n);
      OGRGeometry* g = nullptr;
      OGRGeometryFactory::createFromWkt(wkt, &wgs84, &g);
      ASSERT_EQ(g->transformTo(&utm), OGRERR_NONE);
      f.SetGeometryDirectly(g);
      ASSERT_EQ(l->CreateFeature(&f), OGRERR_NONE);
    };
    add("North", "POLYGON((-3.484 40.189,-3.480 40.189,-3.480 40.191,-3.484 40.191,-3.484 40.189))");
    add("South", "POLYGON((-3.484 40.185,-3.480 40.185,-3.480 40.187,-3.484 40.187,-3.484 40.185))");
    add("pond", "POLYGON((-3.482 40.1895,-3.4817 40.1895,-3.4817 40.1897,-3.482 40.1897,-3.482 40.1895))");
  }
  const std::string square = "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
                             "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n";
  auto yaml = [&](const std::string& feature) {
    return Replace(kValid, square, "  file: " + (dir / "farm.shp").string() + "\n" + feature);
  };
  EXPECT_TRUE(FailsWith(yaml(""), "farm.shp: holds 2 separate fields ('North', 'South'); say "
                                  "which to survey with field.feature: NAME", 0));
  EXPECT_TRUE(FailsWith(yaml("  feature: West\n"),
                        "has no polygon named 'West' (field.feature); its polygons are 'North', "
                        "'South', 'pond'", 0));
  const Config c = LoadConfig(WriteFile(dir / "m.yaml", yaml("  feature: North\n")));
  EXPECT_NEAR(c.mission.field.GrossAreaM2(), 340.7 * 222.1, 400.0);
  // The pond, and the YAML's well; South is another field.
  EXPECT_EQ(c.mission.field.no_fly.size(), 2u);
  EXPECT_EQ(c.mission.field.name, "North");
}

// Found by fuzz_field_file: an empty <Polygon> has no exterior ring.
TEST(Config, AnEmptyPolygonInAFieldFileIsNoBoundary) {
  const auto dir = FreshDir("empty_polygon");
  WriteFile(dir / "field.kml",
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document>\n"
            "<Placemark><name>plot</name><Polygon></Polygon></Placemark>\n"
            "</Document></kml>\n");
  const std::string square = "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
                             "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n";
  EXPECT_TRUE(FailsWith(Replace(kValid, square, "  file: " + (dir / "field.kml").string() + "\n"),
                        "field.kml: holds no polygon to use as the field boundary", 0));
}

TEST(Config, ShippedDatasetsLoad) {
  Config b = LoadConfig(testing_util::SourcePath("datasets/belmonte/mission.yaml"));
  EXPECT_EQ(b.mission.fleet.size(), 3u);
  EXPECT_EQ(b.mission.frame.epsg(), 32630);
  const mission::Box box = b.mission.field.Bounds();
  EXPECT_NEAR(box.WidthM(), 327.0, 3.0);
  EXPECT_NEAR(box.HeightM(), 195.0, 3.0);
  const double fill = b.mission.field.GrossAreaM2() / (box.WidthM() * box.HeightM());
  EXPECT_NEAR(fill, 0.65, 0.05);
  EXPECT_EQ(b.grid.mode, planning::GridMode::kFootprint);  // the mapping job
  Config paper = LoadConfig(testing_util::SourcePath("datasets/belmonte/paper_grid.yaml"));
  EXPECT_EQ(paper.grid.mode, planning::GridMode::kFixed);
  EXPECT_EQ(paper.grid.rows, 10);

  Config m = LoadConfig(testing_util::SourcePath("datasets/mendoza_pivots/mission.yaml"));
  EXPECT_EQ(m.mission.frame.epsg(), 32719);  // southern hemisphere
  EXPECT_EQ(m.mission.field.no_fly.size(), 2u);
  EXPECT_EQ(m.mission.field.sites.size(), 2u);

  Config l = LoadConfig(testing_util::SourcePath("datasets/lamancha_large/mission.yaml"));
  EXPECT_GE(l.mission.field.NetAreaM2(), 50e4);
  EXPECT_EQ(l.mission.field.no_fly.size(), 1u);
  EXPECT_DOUBLE_EQ(l.mission.fleet[0].platform.autonomy_min, 30.0);
}

}  // namespace
}  // namespace fleetmap::pipeline

namespace fleetmap::pipeline {
namespace {

// Issue 14: standard YAML that was refused, and valid fields that failed
// later with internal messages.
TEST(Config, MergeKeysAreStandardYaml) {
  const std::string yaml = Replace(
      Replace(kValid, "fleet:\n",
              "x-vehicle: &vehicle {platform: hummingbird, altitude_m: 30, takeoff: base}\nfleet:\n"),
      "  - id: a\n    platform: hummingbird\n    altitude_m: 20\n    speed_mps: 5\n    takeoff: base\n",
      "  - {<<: *vehicle, id: a}\n  - <<: *vehicle\n    id: b\n    altitude_m: 20\n");
  const auto dir = FreshDir("merge");
  const Config c = LoadConfig(WriteFile(dir / "m.yaml", yaml));
  ASSERT_EQ(c.mission.fleet.size(), 2u);
  EXPECT_EQ(c.mission.fleet[0].altitude_m, 30);
  EXPECT_EQ(c.mission.fleet[1].altitude_m, 20);  // its own key wins
  EXPECT_EQ(c.mission.fleet[1].platform.name, "hummingbird");
  EXPECT_EQ(c.mission.fleet[1].takeoff.name, "base");
}

TEST(Config, PartlyOverlappingNoFlyZonesAreMergedAndPlanned) {
  const std::string yaml = Replace(
      kValid,
      "  no_fly:\n    - name: well\n      boundary: [[40.1900, -3.4830], [40.1900, -3.4829], "
      "[40.1901, -3.4829]]\n",
      "  no_fly:\n"
      "    - {name: a, boundary: [[40.1900, -3.4830], [40.1900, -3.4825], [40.1904, -3.4825], "
      "[40.1904, -3.4830]]}\n"
      "    - {name: b, boundary: [[40.1902, -3.4827], [40.1902, -3.4822], [40.1906, -3.4822], "
      "[40.1906, -3.4827]]}\n"
      "    - {name: c, boundary: [[40.1903, -3.4829], [40.1903, -3.4824], [40.1908, -3.4824], "
      "[40.1908, -3.4829]]}\n");
  const auto dir = FreshDir("overlap");
  const auto file = WriteFile(dir / "m.yaml", yaml);
  const Config c = LoadConfig(file);
  ASSERT_EQ(c.mission.field.no_fly.size(), 1u);
  EXPECT_EQ(c.mission.field.no_fly[0].name, "a + b + c");
  // Before: exit 4, "polygon difference failed (is GDAL built with GEOS?)".
  const auto r = RunFleetmap({"plan", file.string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("warning: no-fly zones a + b + c overlap and are flown round as one"),
            std::string::npos) << r.out;
}

TEST(Config, PolygonsInsideAKmlMultiGeometryOrAGeoJsonGeometryCollection) {
  const auto dir = FreshDir("collections");
  WriteFile(dir / "field.kml", R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2"><Document><Placemark><name>plot</name>
<MultiGeometry><Point><coordinates>-3.4841,40.1889</coordinates></Point>
<Polygon><outerBoundaryIs><LinearRing><coordinates>-3.484,40.189 -3.480,40.189 -3.480,40.191
-3.484,40.191 -3.484,40.189</coordinates></LinearRing></outerBoundaryIs></Polygon>
</MultiGeometry></Placemark></Document></kml>)");
  WriteFile(dir / "field.geojson", R"({"type": "Feature", "properties": {"name": "plot"},
    "geometry": {"type": "GeometryCollection", "geometries": [{"type": "Polygon",
    "coordinates": [[[-3.484, 40.189], [-3.480, 40.189], [-3.480, 40.191], [-3.484, 40.191],
    [-3.484, 40.189]]]}]}})");
  for (const char* file : {"field.kml", "field.geojson"}) {
    const std::string yaml = Replace(kValid,
        "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
        "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n",
        std::string("  file: ") + file + "\n");
    const Config c = LoadConfig(WriteFile(dir / "m.yaml", yaml));
    EXPECT_NEAR(c.mission.field.GrossAreaM2(), 340.7 * 222.1, 400.0) << file;
    EXPECT_EQ(c.mission.field.name, "plot") << file;
  }
}

}  // namespace
}  // namespace fleetmap::pipeline

namespace fleetmap::pipeline {
namespace {

// fuzz_mission_yaml's input on which yaml-cpp 0.7's LoadAll never returned:
// a mission file that yaml-cpp reads as two documents.
TEST(Config, AFileYamlCppReadsAsTwoDocumentsIsOneClearError) {
  const auto r = RunFleetmap(
      {"validate", testing_util::SourcePath("tests/data/yaml_cpp_loadall_loop.yaml")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("yaml_cpp_loadall_loop.yaml:8: the file holds more than one YAML document"),
            std::string::npos) << r.err;
}

}  // namespace
}  // namespace fleetmap::pipeline

namespace fleetmap::pipeline {
namespace {

// The energy model's efficiency was 0.7 whatever the platform's published
// endurance: the Hummingbird hovered 28.3 min against Table V's 25.
TEST(Config, APlatformsEnergyModelIsCalibratedByItsEndurance) {
  const auto dir = testing_util::FreshDir("calibration");
  const std::string platforms =
      "platforms:\n  long:\n    base: hummingbird\n    autonomy_min: 30\n"
      "  fixed:\n    base: hummingbird\n    physics: {power_efficiency: 0.5}\n";
  const Config c = LoadConfig(testing_util::WriteFile(
      dir / "long.yaml",
      testing_util::Replace(std::string(testing_util::kValid) + platforms,
                            "platform: hummingbird", "platform: long")));
  EXPECT_NEAR(control_sim::HoverEnduranceMin(c.mission.fleet[0].platform.physics), 30.0, 0.01);
  const Config f = LoadConfig(testing_util::WriteFile(
      dir / "fixed.yaml",
      testing_util::Replace(std::string(testing_util::kValid) + platforms,
                            "platform: hummingbird", "platform: fixed")));
  EXPECT_EQ(f.mission.fleet[0].platform.physics.power_efficiency, 0.5);  // given: kept
  const std::string never =
      "platforms:\n  never:\n    base: hummingbird\n    autonomy_min: 200\n";
  const auto r = testing_util::RunFleetmap(
      {"validate", testing_util::WriteFile(dir / "never.yaml", std::string(testing_util::kValid) + never)
                       .string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("platforms.never: its battery (physics.battery_wh 23.3 Wh) cannot keep it "
                       "hovering for autonomy_min = 200.0 min"),
            std::string::npos)
      << r.err;
}

// Issue 34: cameras and altitudes that no survey has. Each validated
// before: a 179.9999-degree lens with a 45 836 km footprint, a focal length
// of 1e-300 mm with a footprint printed as a 300-digit number.
std::string WithCamera(const std::string& camera, const std::string& altitude = "20") {
  std::string yaml = Replace(std::string(kValid), "    platform: hummingbird\n",
                             "    platform: hummingbird\n    camera: c\n");
  yaml = Replace(yaml, "    altitude_m: 20\n", "    altitude_m: " + altitude + "\n");
  return yaml + "cameras:\n  c: " + camera + "\n";
}

TEST(Config, ALensWiderThanAPinholeCameraHoldsIsAnError) {
  EXPECT_TRUE(FailsWith(WithCamera("{focal_length_mm: 4.5, hfov_deg: 179.9999}"),
                        "cameras.c.hfov_deg: expected a number (0, 150], got 179.9999", 25));
  EXPECT_TRUE(FailsWith(WithCamera("{focal_length_mm: 1, sensor_size_mm: [10, 8]}"),
                        "cameras.c: its field of view is 157.4 degrees, wider than the 150", 25));
}

TEST(Config, AFocalLengthNoCameraHasIsAnError) {
  EXPECT_TRUE(FailsWith(WithCamera("{focal_length_mm: 1e-300}"),
                        "cameras.c.focal_length_mm: expected a number [0.5, 1000], got 1e-300",
                        25));
}

TEST(Config, AnAltitudeWhosePhotosNoSurveyFliesIsAnError) {
  // A 1 mm lens at 500 m: 2.4 m a pixel.
  EXPECT_TRUE(FailsWith(WithCamera("{focal_length_mm: 1, sensor_size_mm: [6.17, 4.55]}", "500"),
                        "fleet[0].altitude_m: at 500.0 m camera 'c' takes photos of 3085.0 x "
                        "2275.0 m at 241.016 cm a pixel, outside the 0.05 to 100 cm a pixel",
                        17));
  // A 1000 mm lens at 1 m: a pixel of 0.4 micrometres.
  EXPECT_TRUE(FailsWith(WithCamera("{focal_length_mm: 1000, sensor_size_mm: [0.5, 0.5]}", "1"),
                        "fleet[0].altitude_m: at 1.0 m camera 'c'", 17));
}

// A platform as fast as a racing drone validated at 90 m/s (324 km/h).
TEST(Config, ASpeedNoSurveyFliesIsAnError) {
  std::string yaml = Replace(std::string(kValid), "    platform: hummingbird\n",
                             "    platform: racer\n");
  yaml = Replace(yaml, "    speed_mps: 5\n", "    speed_mps: 80\n");
  yaml += "platforms:\n  racer: {base: hummingbird, max_speed_mps: 90}\n";
  EXPECT_TRUE(FailsWith(yaml, "platforms.racer.max_speed_mps: expected a number (0, 40], got 90",
                        24));
  EXPECT_TRUE(FailsWith(yaml, "fleet[0].speed_mps: expected a number (0, 40], got 80", 17));
}

}  // namespace
}  // namespace fleetmap::pipeline
