// Names that become files: the one rule that keeps them inside OUT.
#include "core/safe_name.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/test_util.h"

namespace fleetmap {
namespace {

namespace fs = std::filesystem;
using testing_util::FreshDir;

TEST(SafeName, AcceptsPlainIdsAndRefusesPathsControlBytesAndFleetmapsOwnNames) {
  for (const std::string& ok : std::vector<std::string>{"u1", "Hummingbird-2_a", "A", std::string(32, 'x')}) {
    EXPECT_EQ(SafeNameProblem(ok), "") << ok;
  }
  const std::pair<std::string, std::string> bad[] = {
      {"", "is empty"},
      {"../../x", "holds '.'"},
      {"/some/abs/x", "holds '/'"},
      {"sub/../a", "holds '/'"},
      {"a,b", "holds ','"},
      {"a\nb", "holds byte 0x0a"},
      {"vi\xc3\xb1" "a", "holds byte 0xc3"},
      {"metrics", "is a name fleetmap or Windows keeps for itself ('metrics')"},
      {"Cameras", "('cameras')"},
      {"NUL", "('nul')"},
      {std::string(33, 'x'), "is 33 characters long"},
  };
  for (const auto& [name, why] : bad) {
    EXPECT_NE(SafeNameProblem(name).find(why), std::string::npos)
        << "'" << name << "': " << SafeNameProblem(name);
  }
  EXPECT_EQ(FoldCase("Ab-C_1"), "ab-c_1");
}

TEST(OutputPath, RefusesEveryNameThatIsNotOnePlainFileInside) {
  const fs::path dir = FreshDir("out");
  EXPECT_EQ(OutputPath(dir, "u1.plan"), dir / "u1.plan");
  for (const std::string& name : std::vector<std::string>
       {"", ".", "..", "../x.plan", "/etc/x.plan", "a/b.plan", std::string("a\0b", 3)}) {
    try {
      OutputPath(dir, name);
      ADD_FAILURE() << "accepted '" << name << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), 3);
      EXPECT_NE(std::string(e.what()).find("not a plain file name inside the output folder"),
                std::string::npos);
    }
  }
}

}  // namespace
}  // namespace fleetmap
