// The catalogue of bad inputs (issue 9): each one, given to `fleetmap run`,
// must give one clear error naming the file and the value, a non-zero exit
// code, no crash, and no output that looks complete. The disk that fills up
// while the mosaic is written is in tests/imaging/mosaic_test.cc (it needs
// photos); corrupt photos too.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using testing_util::FreshDir;
using testing_util::kValid;
using testing_util::Replace;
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

std::vector<BadInput> Catalogue() {
  auto edit = [](std::string from, std::string to) {
    return [from, to](const fs::path&) { return Replace(kValid, from, to); };
  };
  return {
      {"malformed_yaml", edit("grid:\n", "grid: [\n"), 2, {"malformed YAML"}},
      {"tab_indentation", edit("name: square\n", "name: square\n\tseed: 1\n"), 2,
       {":2: malformed YAML: illegal tab"}},
      {"wrong_type", edit("speed_mps: 5", "speed_mps: fast"), 2,
       {":17: fleet[0].speed_mps: expected a number, got 'fast'"}},
      {"list_for_a_map", edit("grid:\n  front_overlap: 0.6\n  side_overlap: 0.4\n",
                              "grid: [0.6, 0.4]\n"),
       2, {":19: grid: expected a mapping of keys, got a list"}},
      {"nan", edit("front_overlap: 0.6", "front_overlap: .nan"), 2,
       {":20: grid.front_overlap: expected a finite number, got '.nan'"}},
      {"infinity", edit("altitude_m: 20", "altitude_m: .inf"), 2,
       {":16: fleet[0].altitude_m: expected a finite number, got '.inf'"}},
      {"minus_infinity", edit("speed_mps: 5", "speed_mps: -.inf"), 2,
       {":17: fleet[0].speed_mps: expected a finite number, got '-.inf'"}},
      {"huge_altitude", edit("altitude_m: 20", "altitude_m: 1e300"), 2,
       {":16: fleet[0].altitude_m: expected a number (0, 500], got 1e300"}},
      {"huge_latitude", edit("[40.1890, -3.4840]", "[1e308, -3.4840]"), 2,
       {":4: field.boundary[0][0] (lat): expected a number [-90, 90], got 1e308"}},
      {"huge_seed", edit("name: square\n", "name: square\nseed: 99999999999999999999999\n"), 2,
       {":2: seed: expected a number [0, 9.0072e+15], got 99999999999999999999999"}},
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
  EXPECT_NE(r.err.find(c.name == std::string("corrupt_field_file") ? "field.geojson"
                                                                    : mission.string()),
            std::string::npos)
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

}  // namespace
}  // namespace fleetmap::pipeline
