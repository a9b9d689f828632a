// Issue 36, class 4: fleetmap reads the user's files and writes nothing
// beside them, whichever library reads them (GDAL's GML driver wrote a .gfs
// schema cache beside a GML field file). Each kind of field file is read from
// a folder made read-only; the folder is compared byte for byte after, since
// root (as in CI) writes through the permissions.
#include <gtest/gtest.h>
#include <gdal_priv.h>
#include <gdal_utils.h>

#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using testing_util::FreshDir;
using testing_util::Replace;
using testing_util::RunFleetmap;
using testing_util::SmallSquare;
using testing_util::WriteFile;

const char* kSmallSquareBoundary =
    "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4820]\n"
    "    - [40.1895, -3.4820]\n    - [40.1895, -3.4840]\n";

const char* kFieldGeoJson = R"({"type": "FeatureCollection", "features": [
 {"type": "Feature", "properties": {"name": "plot", "role": "boundary"},
  "geometry": {"type": "Polygon", "coordinates": [[[-3.4840, 40.1890], [-3.4820, 40.1890],
   [-3.4820, 40.1895], [-3.4840, 40.1895], [-3.4840, 40.1890]]]}}]})";

struct FieldKind {
  const char* driver;     // GDAL's short name; empty for the GeoJSON as written
  const char* file;
  std::vector<std::string> creation;  // dataset creation options
};

// gtest and ctest name a case by its file, not by its bytes.
void PrintTo(const FieldKind& k, std::ostream* os) { *os << k.file; }

// The field in `kind`'s format, in `dir`, translated from the GeoJSON in
// `scratch`.
fs::path WriteField(const fs::path& scratch, const fs::path& dir, const FieldKind& kind) {
  fs::create_directories(scratch);
  fs::create_directories(dir);
  const fs::path geojson = WriteFile(scratch / "field.geojson", kFieldGeoJson);
  if (std::string(kind.driver).empty()) return WriteFile(dir / kind.file, kFieldGeoJson);
  GDALAllRegister();
  std::vector<std::string> args{"-f", kind.driver};
  for (const std::string& c : kind.creation) args.insert(args.end(), {"-dsco", c});
  CPLStringList argv;
  for (const std::string& a : args) argv.AddString(a.c_str());
  GDALVectorTranslateOptions* options = GDALVectorTranslateOptionsNew(argv.List(), nullptr);
  GDALDatasetH source = GDALOpenEx(geojson.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr);
  EXPECT_NE(source, nullptr);
  const fs::path out = dir / kind.file;
  GDALDatasetH made = GDALVectorTranslate(out.c_str(), nullptr, 1, &source, options, nullptr);
  EXPECT_NE(made, nullptr) << kind.driver << ": " << CPLGetLastErrorMsg();
  GDALClose(made);
  GDALClose(source);
  GDALVectorTranslateOptionsFree(options);
  return out;
}

// Every file below `dir` with its bytes.
std::map<fs::path, std::string> Contents(const fs::path& dir) {
  std::map<fs::path, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[e.path()] = testing_util::ReadFile(e.path());
  }
  return files;
}

void SetWritable(const fs::path& dir, bool writable) {
  const fs::perms w = fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    fs::permissions(e.path(), w, writable ? fs::perm_options::add : fs::perm_options::remove);
  }
  fs::permissions(dir, w, writable ? fs::perm_options::add : fs::perm_options::remove);
}

class ReadOnlyField : public ::testing::TestWithParam<FieldKind> {};

TEST_P(ReadOnlyField, ValidateAndPlanWriteNothingBesideIt) {
  const FieldKind& kind = GetParam();
  const fs::path dir = FreshDir(std::string("read_only_") + kind.file);
  const fs::path inputs = dir / "inputs";
  WriteField(dir / "scratch", inputs, kind);
  WriteFile(inputs / "mission.yaml",
            Replace(SmallSquare(), kSmallSquareBoundary, std::string("  file: ") + kind.file + "\n"));
  const auto before = Contents(inputs);
  SetWritable(inputs, false);
  const std::string mission = (inputs / "mission.yaml").string();
  const auto validated = RunFleetmap({"validate", mission});
  const auto planned = RunFleetmap({"plan", mission, "-o", (dir / "out").string()});
  SetWritable(inputs, true);
  EXPECT_EQ(validated.exit_code, 0) << validated.err;
  EXPECT_EQ(planned.exit_code, 0) << planned.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "plan"));
  const auto after = Contents(inputs);
  for (const auto& [path, bytes] : after) {
    EXPECT_TRUE(before.count(path)) << path << ": written beside the user's field file";
  }
  EXPECT_EQ(after, before);
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, ReadOnlyField,
    ::testing::Values(FieldKind{"", "field.geojson", {}},
                      // Without a schema (.xsd), as most GML in the wild comes.
                      FieldKind{"GML", "field.gml", {"XSISCHEMA=OFF"}},
                      FieldKind{"GPKG", "field.gpkg", {}},
                      FieldKind{"KML", "field.kml", {}},
                      FieldKind{"ESRI Shapefile", "field.shp", {}}),
    [](const ::testing::TestParamInfo<FieldKind>& i) {
      return fs::path(i.param.file).extension().string().substr(1);
    });

}  // namespace
}  // namespace fleetmap::pipeline
