// The catalogue of bad inputs (issue 9): each one, given to `fleetmap run`,
// must give one clear error naming the file and the value, a non-zero exit
// code, no crash, and no output that looks complete. The disk that fills up
// while the mosaic is written is in tests/imaging/mosaic/mosaic_test.cc (it needs
// photos); corrupt photos too.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "imaging/exif_tags.h"
#include "tests/support/small_photo.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using testing_util::FreshDir;
using testing_util::kValid;
using testing_util::Replace;
using testing_util::SmallSquare;
using testing_util::RunFleetmap;
using testing_util::WriteFile;

const char* kBoundary =
    "  boundary:\n    - [40.1890, -3.4840]\n    - [40.1890, -3.4800]\n"
    "    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n";

struct BadInput {
  const char* name;
  // The mission file's text, from the valid one; `dir` is where it will be.
  std::function<std::string(const fs::path& dir)> yaml;
  int exit_code;
  std::vector<std::string> message;  // each must be in stderr
};

// gtest and ctest name a case by its name, not by its bytes.
void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

const char* kVehicle =
    "  - id: a\n    platform: hummingbird\n    altitude_m: 20\n    speed_mps: 5\n"
    "    takeoff: base\n    batteries: 3\n";

// The fixture with `n` vehicles v0, v1, ... instead of its one.
std::string Fleet(int n, const std::string& grid = "") {
  std::string fleet;
  for (int i = 0; i < n; ++i) {
    fleet += "  - {id: v" + std::to_string(i) + ", platform: hummingbird, altitude_m: 20, "
             "takeoff: base}\n";
  }
  return Replace(Replace(kValid, kVehicle, fleet), "grid:\n", "grid:\n" + grid);
}

const char* kZone =
    "  no_fly:\n    - name: well\n      boundary: [[40.1900, -3.4830], [40.1900, -3.4829], "
    "[40.1901, -3.4829]]\n";

std::vector<BadInput> Catalogue() {
  auto edit = [](std::string from, std::string to) {
    return [from, to](const fs::path&) { return Replace(kValid, from, to); };
  };
  auto boundary = [](const std::string& a, const std::string& b, const std::string& c,
                     const std::string& d) {
    return [=](const fs::path&) {
      return Replace(Replace(kValid, kBoundary,
                             "  boundary:\n    - " + a + "\n    - " + b + "\n    - " + c +
                                 "\n    - " + d + "\n"),
                     kZone, "");
    };
  };
  return {
      {"malformed_yaml", edit("grid:\n", "grid: [\n"), 2, {"malformed YAML"}},
      {"tab_indentation", edit("name: square\n", "name: square\n\tseed: 1\n"), 2,
       {":2: malformed YAML: illegal tab"}},
      {"wrong_type", edit("speed_mps: 5", "speed_mps: fast"), 2,
       {":17: fleet[0].speed_mps: expected a number, got 'fast'"}},
      {"list_for_a_map", edit("grid:\n  front_overlap: 0.6\n  side_overlap: 0.4\n",
                              "grid: [0.6, 0.4]\n"),
       2, {":20: grid: expected a mapping of keys, got a list"}},
      {"nan", edit("front_overlap: 0.6", "front_overlap: .nan"), 2,
       {":21: grid.front_overlap: expected a finite number, got '.nan'"}},
      {"infinity", edit("altitude_m: 20", "altitude_m: .inf"), 2,
       {":16: fleet[0].altitude_m: expected a finite number, got '.inf'"}},
      {"minus_infinity", edit("speed_mps: 5", "speed_mps: -.inf"), 2,
       {":17: fleet[0].speed_mps: expected a finite number, got '-.inf'"}},
      {"huge_altitude", edit("altitude_m: 20", "altitude_m: 1e300"), 2,
       {":16: fleet[0].altitude_m: expected a number (0, 500], got 1e300"}},
      {"huge_latitude", edit("[40.1890, -3.4840]", "[1e308, -3.4840]"), 2,
       {":4: field.boundary[0][0] (lat): expected a number [-90, 90], got 1e308"}},
      {"huge_seed", edit("name: square\n", "name: square\nseed: 99999999999999999999999\n"), 2,
       {":2: seed: expected a number [0, 9007199254740991], got 99999999999999999999999"}},
      {"grid_too_fine", edit("front_overlap: 0.6", "front_overlap: 0.999999"), 2,
       {"exceeds grid.max_cells = 5000000; fly higher"}},
      {"duplicate_key", edit("  - id: a\n", "  - id: a\n    id: b\n"), 2,
       {":15: fleet[0].id: duplicate key (first given on line 14)"}},
      {"empty_file", [](const fs::path&) { return std::string(); }, 2,
       {"the file is empty; expected a mission mapping"}},
      {"binary_garbage", [](const fs::path&) { return std::string("\x7f" "ELF\x01\x00\xff\xfe", 8); },
       2, {"not a text file: byte 0x7f at offset 0 (line 1); expected a YAML mission file"}},
      {"latin1_text", edit("name: square\n", "name: Belmonte de Tajo, vi\xf1" "edo\n"), 2,
       {"not UTF-8 text: byte 0xf1 at offset 26 (line 1); save the file as UTF-8"}},
      {"empty_field", edit(kBoundary, "  boundary: []\n"), 2,
       {":3: field.boundary: expected at least 3 [lat, lon] vertices, got an empty list"}},
      {"self_intersecting_field",
       edit("    - [40.1910, -3.4800]\n    - [40.1910, -3.4840]\n",
            "    - [40.1910, -3.4840]\n    - [40.1910, -3.4800]\n"),
       2, {":4: field.boundary: the field boundary is self-intersecting"}},
      {"no_fly_zone_covering_the_field",
       edit("[[40.1900, -3.4830], [40.1900, -3.4829], [40.1901, -3.4829]]",
            "[[40.1889, -3.4841], [40.1889, -3.4799], [40.1911, -3.4799], [40.1911, -3.4841]]"),
       2, {":3: field: no-fly zones cover the whole field: nothing to fly"}},
      {"vehicle_that_cannot_reach_the_field",
       edit("position: [40.1889, -3.4841]", "position: [40.6889, -3.4841]"), 2,
       {"a cannot reach the field: the transit takes"}},
      {"takeoff_site_inside_a_no_fly_zone",
       edit("[[40.1900, -3.4830], [40.1900, -3.4829], [40.1901, -3.4829]]",
            "[[40.1885, -3.4845], [40.1885, -3.4835], [40.1895, -3.4835], [40.1895, -3.4845]]"),
       2, {"a: its take-off site 'base' is inside the no-fly zone 'well'"}},
      // Issue 14: names that would become paths outside OUT, or clash.
      {"id_that_climbs_out_of_out", edit("id: a\n", "id: ../../x\n"), 2,
       {":14: fleet[0].id: '../../x' holds '.'; a vehicle id names its files, so it must be 1 "
        "to 32 of the characters A-Z a-z 0-9 _ -"}},
      {"id_that_is_an_absolute_path", edit("id: a\n", "id: /some/abs/x\n"), 2,
       {":14: fleet[0].id: '/some/abs/x' holds '/'"}},
      {"empty_id", edit("id: a\n", "id: ''\n"), 2, {":14: fleet[0].id: '' is empty"}},
      {"id_of_a_file_fleetmap_writes", edit("id: a\n", "id: Metrics\n"), 2,
       {":14: fleet[0].id: 'Metrics' is a name fleetmap or Windows keeps for itself ('metrics')"}},
      {"id_with_a_comma", edit("id: a\n", "id: 'a,b'\n"), 2,
       {":14: fleet[0].id: 'a,b' holds ','"}},
      {"id_with_a_newline", edit("id: a\n", "id: \"a\\nb\"\n"), 2,
       {":14: fleet[0].id: 'a\\x0ab' holds byte 0x0a"}},
      {"ids_that_differ_only_in_case",
       edit("    takeoff: base\n",
            "    takeoff: base\n  - id: A\n    platform: hummingbird\n    takeoff: base\n"),
       2, {":19: fleet[1].id: duplicate vehicle id 'A' (fleet[0] is 'a'; ids are compared without "
           "regard to case"}},
      {"id_with_a_nul", edit("id: a\n", "id: \"a\\0b\"\n"), 2,
       {":14: fleet[0].id: 'a\\x00b' holds byte 0x00"}},
      {"id_too_long", edit("id: a\n", "id: " + std::string(33, 'u') + "\n"), 2,
       {":14: fleet[0].id: '" + std::string(33, 'u') + "' is 33 characters long"}},
      {"id_of_a_windows_device", edit("id: a\n", "id: con\n"), 2,
       {":14: fleet[0].id: 'con' is a name fleetmap or Windows keeps for itself ('con')"}},
      // Issue 14: what YAML says that was silently taken another way.
      {"key_without_a_value", edit("altitude_m: 20", "altitude_m: ~"), 2,
       {":16: fleet[0].altitude_m: the key is given without a value ('~', 'null' or nothing); "
        "give a value, or remove the key for the default"}},
      {"second_yaml_document", [](const fs::path&) { return std::string(kValid) + "---\nname: b\n"; },
       2, {":23: the file holds more than one YAML document (the second starts here); a mission "
           "file is one mapping"}},
      {"fractional_pixels",
       [](const fs::path&) {
         return Replace(Replace(kValid, "fleet:\n",
                                "cameras:\n  cam:\n    resolution_px: [640.7, 480.2]\nfleet:\n"),
                        "    takeoff: base\n", "    takeoff: base\n    camera: cam\n");
       },
       2, {"cameras.cam.resolution_px[0]: expected a whole number of pixels, got 640.7",
           "cameras.cam.resolution_px[1]: expected a whole number of pixels, got 480.2"}},
      {"site_name_given_twice",
       edit("    - {name: base, position: [40.1889, -3.4841]}\n",
            "    - {name: base, position: [40.1889, -3.4841]}\n"
            "    - {name: base, position: [40.3889, -3.4841]}\n"),
       2, {":3: field.sites: the site name 'base' is given twice, 22200 m apart; give each site its "
           "own name"}},
      {"takeoff_name_of_a_megabyte", edit("takeoff: base", "takeoff: " + std::string(1 << 20, 'b')),
       2, {":14: fleet[0].takeoff: no site named 'bbbb", "... (1048576 bytes)' in field.sites"}},
      // Issue 14: geometry that UTM or the planner cannot take.
      {"field_across_the_antimeridian",
       boundary("[-17.10, 179.998]", "[-17.10, -179.998]", "[-17.12, -179.998]",
                "[-17.12, 179.998]"),
       2, {":4: field.boundary: the field spans longitudes -179.9980 to 179.9980: it crosses the "
           "antimeridian (180 deg), which fleetmap does not support"}},
      {"field_near_the_pole",
       boundary("[88.1890, -3.4840]", "[88.1890, -3.4800]", "[88.1910, -3.4800]",
                "[88.1910, -3.4840]"),
       2, {":4: field.boundary: field centroid latitude", "is outside UTM's range [-84, 84]; "
           "fleetmap plans in UTM, which covers 84 deg S to 84 deg N"}},
      {"field_of_one_square_metre",
       boundary("[40.190000, -3.480000]", "[40.190000, -3.479988]", "[40.190009, -3.479988]",
                "[40.190009, -3.480000]"),
       2, {":3: field: the field is 1.0 m^2: too small to survey"}},
      // 10 000 km^2 for two vehicles: the negotiation never agreed, and said
      // only "no agreement after 3 restarts" (exit 4).
      {"field_far_beyond_the_fleet",
       [](const fs::path&) {
         return Replace(Replace(Replace(kValid, kBoundary,
                                        "  boundary:\n    - [40.0, -3.5]\n    - [40.0, -2.3]\n"
                                        "    - [40.9, -2.3]\n    - [40.9, -3.5]\n"),
                                kZone, ""),
                        kVehicle,
                        "  - {id: a, platform: hummingbird, takeoff: base, altitude_m: 100}\n"
                        "  - {id: b, platform: hummingbird, takeoff: base, altitude_m: 100}\n");
       },
       2, {"no agreement after 3 restarts", "; the fleet can survey about 59.27 ha of the field's "
           "1016515.20 ha (add vehicles"}},
      {"field_file_in_metres_without_a_crs",
       [](const fs::path& dir) {
         WriteFile(dir / "field.geojson",
                   R"({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
                     "coordinates": [[[450000, 4449000], [450300, 4449000], [450300, 4449200],
                     [450000, 4449200], [450000, 4449000]]]}})");
         return Replace(Replace(kValid, kBoundary, "  file: field.geojson\n"), kZone, "");
       },
       2, {"field.geojson: its coordinates, such as (450000.000000, 4449000.000000), are not "
           "longitude and latitude in degrees", "(a Shapefile without its .prj?)"}},
      // Issue 14: limits of the encodings and of the plans, said at once.
      {"fleet_of_300_vehicles", [](const fs::path&) { return Fleet(300); }, 2,
       {":14: fleet: 300 vehicles; the negotiation names each vehicle in one byte, so a fleet has "
        "at most 254: split the field into several missions"}},
      {"altitude_layers_above_the_maximum",
       [](const fs::path&) { return Fleet(60, "  separation: altitude\n"); }, 2,
       {"grid.separation: altitude layers 12.2 m apart for 60 vehicles reach 739.8 m (v59), "
        "above the 500 m that altitude_m allows"}},
      {"no_battery", edit("    batteries: 3\n", "    batteries: 0\n"), 2,
       {":19: fleet[0].batteries: expected a number [1, 100], got 0"}},
      {"half_a_battery", edit("    batteries: 3\n", "    batteries: 2.5\n"), 2,
       {":19: fleet[0].batteries: expected a whole number, got 2.5"}},
      {"negative_battery_swap", edit("grid:\n", "simulation:\n  battery_swap_s: -1\ngrid:\n"), 2,
       {":21: simulation.battery_swap_s: expected a number [0, 86400], got -1"}},
      {"abort_after_landing", edit("grid:\n", "simulation:\n  abort_at_s: {a: 99999}\ngrid:\n"), 2,
       {":21: simulation.abort_at_s.a: 99999 s is after a lands (planned at ",
        "an abort must come during the flight"}},
      {"abort_of_a_vehicle_not_in_the_fleet",
       edit("grid:\n", "simulation:\n  abort_at_s: {A: 100}\ngrid:\n"), 2,
       {":21: simulation.abort_at_s.A: no vehicle 'A' in the fleet (did you mean 'a'?)"}},
      {"allow_partial_not_a_boolean", edit("grid:\n", "allow_partial: maybe\ngrid:\n"), 2,
       {":20: allow_partial: expected true or false, got 'maybe'"}},
      // One pack for a field that takes three: by how much, in ha and min.
      {"fleet_short_of_batteries", edit("    batteries: 3\n", "    batteries: 1\n"), 2,
       {"the fleet cannot cover the field with the batteries it has: 4.68 ha and 31.4 min of "
        "flight short", "(a lacks 31.4 min for 352 of its 557 cells with 1 pack(s))",
        "allow_partial: true"}},
      {"search_budget_past_its_maximum",
       edit("grid:\n", "coverage:\n  node_budget: 1000000000000\ngrid:\n"), 2,
       {":21: coverage.node_budget: expected a number [1, 1000000000], got 1000000000000"}},
      {"strips_that_leave_nothing_to_photograph", [](const fs::path&) { return Fleet(40); }, 2,
       {"the plans photograph none of the field's 587 target cells (QoS 0 %): 587 of them are "
        "security strips between 40 vehicles' shares"}},
      // Inputs are files of a size with a bound (core/input_file.h): a FIFO
      // blocked the run forever.
      {"field_file_that_is_a_fifo",
       [](const fs::path& dir) {
         EXPECT_EQ(mkfifo((dir / "field.geojson").c_str(), 0644), 0);
         return Replace(kValid, kBoundary, "  file: field.geojson\n");
       },
       2, {"field.geojson: the field file is a FIFO (a named pipe), not a file"}},
      {"corrupt_field_file",
       [](const fs::path& dir) {
         WriteFile(dir / "field.geojson", "{\"type\": \"FeatureCollection\", \"features\": [{");
         return Replace(kValid, kBoundary, "  file: field.geojson\n");
       },
       2, {"field.geojson"}},
  };
}

// What a failed run may leave in OUT: nothing a user could take for output.
void ExpectNothingThatLooksComplete(const fs::path& out) {
  for (const std::string& name : testing_util::LeftBehind(out)) {
    ADD_FAILURE() << "left behind: " << (out / name);
  }
}

class BadInputRun : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputRun, GivesOneClearErrorAndNoOutput) {
  const BadInput& c = GetParam();
  const fs::path dir = FreshDir(c.name);
  const fs::path mission = WriteFile(dir / "mission.yaml", c.yaml(dir));
  const fs::path out = dir / "out";
  const auto r = RunFleetmap({"run", mission.string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  for (const std::string& m : c.message) {
    EXPECT_NE(r.err.find(m), std::string::npos) << "stderr lacks '" << m << "':\n" << r.err;
  }
  // The file is named (the field file's errors name that file instead).
  const bool field_file = std::string(c.name).find("field_file") != std::string::npos;
  EXPECT_NE(r.err.find(field_file ? "field.geojson" : mission.string()), std::string::npos)
      << r.err;
  ExpectNothingThatLooksComplete(out);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputRun, ::testing::ValuesIn(Catalogue()),
                         [](const ::testing::TestParamInfo<BadInput>& i) { return i.param.name; });

TEST(BadInput, AnOutputFolderUnderAFileIsRefusedBeforeAnyWork) {
  const fs::path dir = FreshDir("under_file");
  const fs::path mission = WriteFile(dir / "mission.yaml", kValid);
  const fs::path file = WriteFile(dir / "not_a_folder", "x");
  const auto r = RunFleetmap({"run", mission.string(), "-o", (file / "out").string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("cannot write " + (file / "out").string()), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("negotiation:"), std::string::npos) << "it planned first:\n" << r.out;
}

// A read-only folder: chmod for a normal user; root ignores permissions, so
// as root a read-only tmpfs is mounted instead.
TEST(BadInput, AReadOnlyOutputFolderIsRefusedBeforeAnyWork) {
  const fs::path dir = FreshDir("read_only");
  const fs::path mission = WriteFile(dir / "mission.yaml", kValid);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  bool mounted = false;
  if (::geteuid() == 0) {
    mounted = ::mount("tmpfs", out.c_str(), "tmpfs", MS_RDONLY, "size=1m") == 0;
    ASSERT_TRUE(mounted) << "as root, mounting a read-only tmpfs failed: " << std::strerror(errno);
  } else {
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const auto r = RunFleetmap({"run", mission.string(), "-o", out.string()});
  if (mounted) ::umount(out.c_str());
  fs::permissions(out, fs::perms::owner_all);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find(out.string() + ": the output folder is not writable"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("negotiation:"), std::string::npos) << "it planned first:\n" << r.out;
  ExpectNothingThatLooksComplete(out);
}

// Issue 14: commands given an output folder that is not theirs to write,
// or photo folders that once ended the run with an uncaught exception.
struct BadCommand {
  const char* name;
  // Sets the scene in `dir`, where the valid mission is mission.yaml, and
  // returns the command's arguments.
  std::function<std::vector<std::string>(const fs::path& dir)> args;
  int exit_code;
  std::function<std::vector<std::string>(const fs::path& dir)> message;  // each in stderr
};

void PrintTo(const BadCommand& c, std::ostream* os) { *os << c.name; }

// A folder as a user keeps one.
void PutUserFiles(const fs::path& dir) {
  for (const char* rel : {"images/DJI_0001.JPG", "report/final.docx", "notes.txt"}) {
    fs::create_directories((dir / rel).parent_path());
    WriteFile(dir / rel, std::string("the user's ") + rel);
  }
}

// A photo as a drone writes it, at `lat`.
void PutPhoto(const fs::path& path, double lat) {
  imaging::PhotoTags tags = testing_util::SmallPhotoTags();
  tags.lat_deg = lat;
  const std::vector<unsigned char> jpeg = imaging::WithExif(testing_util::SmallJpeg(), tags);
  fs::create_directories(path.parent_path());
  WriteFile(path, std::string(jpeg.begin(), jpeg.end()));
}

std::vector<std::string> Args(std::initializer_list<std::string> a) { return a; }

// Another valid mission beside the fixture's, as d/b.yaml; its path.
std::string OtherMission(const fs::path& d) {
  return WriteFile(d / "b.yaml", Replace(kValid, "altitude_m: 20", "altitude_m: 25")).string();
}

std::vector<BadCommand> CommandCatalogue() {
  auto m = [](const fs::path& d) { return (d / "mission.yaml").string(); };
  auto over_user_files = [m](std::vector<std::string> head) {
    return [m, head](const fs::path& d) {
      PutUserFiles(d / "project");
      std::vector<std::string> a = head;
      if (a.size() == 1) a.push_back(m(d));
      if (a[0] == "mosaic" && a.size() == 2 && a[1] == "--images") {
        PutPhoto(d / "photos" / "a.jpg", 40.19);
        a.push_back((d / "photos").string());
      }
      a.insert(a.end(), {"-o", (d / "project").string()});
      return a;
    };
  };
  auto foreign = [](const fs::path& d) {
    return std::vector<std::string>{(d / "project").string() +
                                    ": is not empty and fleetmap did not make it (it holds "
                                    "'images', and no .fleetmap.json)"};
  };
  auto plan_first = [](const fs::path& d, const std::string& mission) {
    EXPECT_EQ(RunFleetmap({"plan", mission, "-o", (d / "out").string()}).exit_code, 0);
  };
  return {
      {"out_is_the_root", [m](const fs::path& d) { return Args({"run", m(d), "-o", "/"}); }, 2,
       [](const fs::path&) { return Args({"error: output: /: is the root folder"}); }},
      // It said "output: : is the root folder".
      {"out_that_is_an_empty_path", [m](const fs::path& d) { return Args({"run", m(d), "-o", ""}); },
       2,
       [](const fs::path&) {
         return Args({"error: output: the output folder is an empty path (-o ''); give fleetmap a "
                      "folder of its own, e.g. -o out"});
       }},
      {"out_is_the_home_folder",
       [m](const fs::path& d) {
         fs::create_directories(d / "home");
         ::setenv("HOME", (d / "home").c_str(), 1);
         return Args({"plan", m(d), "-o", (d / "home").string()});
       },
       2, [](const fs::path& d) { return Args({(d / "home").string() + ": is your home folder"}); }},
      {"out_is_the_working_folder",
       [m](const fs::path& d) {
         fs::create_directories(d / "work");
         fs::current_path(d / "work");
         return Args({"plan", m(d), "-o", "."});
       },
       2, [](const fs::path&) { return Args({".: is the working folder"}); }},
      {"plan_over_user_files", over_user_files({"plan"}), 2, foreign},
      {"capture_over_user_files", over_user_files({"capture"}), 2, foreign},
      {"run_over_user_files", over_user_files({"run"}), 2, foreign},
      {"report_over_user_files", over_user_files({"report"}), 2, foreign},
      {"mosaic_images_over_user_files", over_user_files({"mosaic", "--images"}), 2, foreign},
      {"out_holds_the_mission_file",
       [m](const fs::path& d) { return Args({"plan", m(d), "-o", d.string()}); }, 2,
       [m](const fs::path& d) { return Args({d.string() + ": holds the input " + m(d)}); }},
      {"out_holds_the_field_file",
       [](const fs::path& d) {
         fs::create_directories(d / "fields");
         WriteFile(d / "fields" / "field.geojson",
                   R"({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
                     "coordinates": [[[-3.4840, 40.1890], [-3.4800, 40.1890], [-3.4800, 40.1910],
                     [-3.4840, 40.1910], [-3.4840, 40.1890]]]}})");
         WriteFile(d / "m2.yaml", Replace(kValid, kBoundary, "  file: fields/field.geojson\n"));
         return Args({"plan", (d / "m2.yaml").string(), "-o", (d / "fields").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "fields").string() + ": holds the input " +
                      (d / "fields" / "field.geojson").string()});
       }},
      {"out_above_the_photo_folder",
       [](const fs::path& d) {
         PutPhoto(d / "x" / "map" / "a.jpg", 40.19);
         return Args({"mosaic", "--images", (d / "x" / "map").string(), "-o", (d / "x").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "x").string() + ": holds the input " + (d / "x" / "map").string()});
       }},
      {"out_record_that_is_not_fleetmaps",
       [m](const fs::path& d) {
         fs::create_directories(d / "out");
         WriteFile(d / "out" / ".fleetmap.json", "{\"entries\": 1}");
         return Args({"plan", m(d), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "out" / ".fleetmap.json").string() +
                      ": not the record fleetmap keeps of what it wrote"});
       }},
      {"file_put_in_a_stage_folder",
       [m, plan_first](const fs::path& d) {
         plan_first(d, m(d));
         WriteFile(d / "out" / "plan" / "mine.kml", "the user's");
         return Args({"plan", m(d), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "out" / "plan" / "mine.kml").string() +
                      ": fleetmap did not write this, and would be lost"});
       }},
      {"report_of_another_missions_outputs",
       [m, plan_first](const fs::path& d) {
         plan_first(d, m(d));
         return Args({"report", OtherMission(d), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "out" / "summary.json").string() +
                      ": was made from another mission file; run fleetmap run"});
       }},
      // Another mission's plan over A's flights: the report once showed B's
      // plan with A's flights.
      {"report_of_a_plan_over_another_missions_flights",
       [](const fs::path& d) {
         const std::string a = WriteFile(d / "a.yaml", SmallSquare()).string();
         EXPECT_EQ(RunFleetmap({"simulate", a, "-o", (d / "out").string()}).exit_code, 0);
         EXPECT_EQ(RunFleetmap({"plan", OtherMission(d), "-o", (d / "out").string()}).exit_code, 0);
         return Args({"report", OtherMission(d), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "out" / "flight").string() + ": is stale: it no longer matches the "
                      "stages before it"});
       }},
      {"report_after_a_failed_run",
       [m, plan_first](const fs::path& d) {
         plan_first(d, m(d));
         WriteFile(d / "far.yaml", Replace(kValid, "position: [40.1889, -3.4841]",
                                           "position: [40.6889, -3.4841]"));
         EXPECT_NE(RunFleetmap({"run", (d / "far.yaml").string(), "-o", (d / "out").string()})
                       .exit_code, 0);
         return Args({"report", m(d), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "out" / "plan").string() +
                      ": is stale: it no longer matches the stages before it"});
       }},
      {"mosaic_images_into_a_missions_outputs",
       [m, plan_first](const fs::path& d) {
         plan_first(d, m(d));
         PutPhoto(d / "photos" / "a.jpg", 40.19);
         PutPhoto(d / "photos" / "b.jpg", 40.1901);
         return Args({"mosaic", "--images", (d / "photos").string(), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "out" / "plan").string() + ": this folder holds a mission's outputs"});
       }},
      {"mission_path_that_is_a_folder",
       [](const fs::path& d) { return Args({"validate", d.string()}); }, 2,
       [](const fs::path& d) { return Args({d.string() + ": is a folder; give the mission file"}); }},
      {"photos_all_tagged_at_one_spot",
       [](const fs::path& d) {
         PutPhoto(d / "photos" / "a.jpg", 40.19);
         PutPhoto(d / "photos" / "b.jpg", 40.19);
         return Args({"mosaic", "--images", (d / "photos").string(), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "photos").string() + ": the geotags of all 2 photos lie within 0.00 m "
                      "of each other, so they give no baseline"});
       }},
      // A mission that is a FIFO, a device or a file past its bound: one
      // error before it is read. The FIFO and /dev/zero blocked forever (the
      // latter growing to 4.1 GB), and 17 MiB of comments were parsed.
      {"mission_that_is_a_fifo",
       [](const fs::path& d) {
         EXPECT_EQ(mkfifo((d / "pipe.yaml").c_str(), 0644), 0);
         return Args({"run", (d / "pipe.yaml").string(), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "pipe.yaml").string() + ": the mission file is a FIFO (a named pipe), not a file"});
       }},
      {"mission_that_is_a_device",
       [](const fs::path& d) { return Args({"run", "/dev/zero", "-o", (d / "out").string()}); }, 2,
       [](const fs::path&) { return Args({"/dev/zero: the mission file is a device, not a file"}); }},
      {"mission_past_its_size_limit",
       [](const fs::path& d) {
         std::string comments;
         while (comments.size() < (17u << 20)) comments += "# a comment line of a mission file\n";
         WriteFile(d / "huge.yaml", comments + kValid);
         return Args({"validate", (d / "huge.yaml").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "huge.yaml").string() +
                      ": the mission file is 17 MiB, more than the 16 MiB fleetmap reads of such a file"});
       }},
      {"geo_file_that_is_a_fifo",
       [](const fs::path& d) {
         PutPhoto(d / "photos" / "a.jpg", 40.19);
         EXPECT_EQ(mkfifo((d / "photos" / "geo.txt").c_str(), 0644), 0);
         return Args({"mosaic", "--images", (d / "photos").string(), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path& d) {
         return Args({(d / "photos" / "geo.txt").string() + ": the geo file is a FIFO (a named pipe), not a file"});
       }},
      {"photo_folder_with_a_link_loop",
       [](const fs::path& d) {
         PutPhoto(d / "photos" / "a.jpg", 40.19);
         fs::create_symlink("loop.jpg", d / "photos" / "loop.jpg");
         return Args({"mosaic", "--images", (d / "photos").string(), "-o", (d / "out").string()});
       },
       2,
       [](const fs::path&) {
         return Args({"1 usable photo(s) of 1 image file(s)",
                      "loop.jpg: skipped, Too many levels of symbolic links"});
       }},
  };
}

// Every file below `dir` with its bytes, but fleetmap's own records.
std::map<fs::path, std::string> Snapshot(const fs::path& dir) {
  std::map<fs::path, std::string> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const fs::path name = it->path().filename();
    if (it->is_symlink() || !it->is_regular_file() || name == ".fleetmap.json" || name == kLockFile) {
      continue;
    }
    files[it->path()] = testing_util::ReadFile(it->path());
  }
  return files;
}

class BadCommandRun : public ::testing::TestWithParam<BadCommand> {};

TEST_P(BadCommandRun, GivesOneClearErrorAndTouchesNoFile) {
  const BadCommand& c = GetParam();
  const fs::path dir = FreshDir(c.name);
  WriteFile(dir / "mission.yaml", kValid);
  const fs::path cwd = fs::current_path();
  const char* home = std::getenv("HOME");
  const std::string saved_home = home ? home : "";
  const std::vector<std::string> args = c.args(dir);
  const auto before = Snapshot(dir);
  const auto r = RunFleetmap(args);
  fs::current_path(cwd);
  if (home) ::setenv("HOME", saved_home.c_str(), 1); else ::unsetenv("HOME");
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  for (const std::string& m : c.message(dir)) {
    EXPECT_NE(r.err.find(m), std::string::npos) << "stderr lacks '" << m << "':\n" << r.err;
  }
  EXPECT_EQ(Snapshot(dir), before) << "a file was added, changed or removed";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadCommandRun, ::testing::ValuesIn(CommandCatalogue()),
                         [](const ::testing::TestParamInfo<BadCommand>& i) { return i.param.name; });

TEST(BadInput, ACaseIsPrintedByItsName) {
  EXPECT_EQ(::testing::PrintToString(Catalogue().front()), Catalogue().front().name);
  EXPECT_EQ(::testing::PrintToString(CommandCatalogue().front()), CommandCatalogue().front().name);
}

}  // namespace
}  // namespace fleetmap::pipeline
