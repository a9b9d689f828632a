// docs/mission_yaml.md's option tables are made from the options' schemas
// (issue 34): a key, range, default or meaning changed in one and not the
// other fails here. After a deliberate change,
//   FLEETMAP_REGENERATE_DOCS=1 build/tests/fleetmap_tests --gtest_filter='OptionDocs.*'
// writes the tables into the page.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "control_sim/simulation_options.h"
#include "core/option_schema.h"
#include "imaging/imaging_options.h"
#include "planning/coverage/coverage.h"
#include "planning/coverage/grid_options.h"
#include "planning/negotiation/negotiation_options.h"
#include "tests/test_util.h"

namespace fleetmap {
namespace {

struct Section {
  std::string heading;
  std::string table;
};

std::vector<Section> Sections() {
  return {{"### `grid`", OptionTable(planning::GridOptions::Schema())},
          {"### `coverage`", OptionTable(planning::CoverageOptions::Schema())},
          {"### `negotiation`", OptionTable(planning::NegotiationOptions::Schema())},
          {"### `simulation`", OptionTable(control_sim::SimulationOptions::Schema())},
          {"### `imaging`", OptionTable(imaging::CaptureOptions::Schema())},
          {"### `mosaic`", OptionTable(imaging::MosaicOptions::Schema())}};
}

// Where the table under `heading` lies in `page`: from its first line that
// starts with "| key |" to the end of its last "|" line. npos when absent.
std::pair<size_t, size_t> TableUnder(const std::string& page, const std::string& heading) {
  const size_t h = page.find(heading + "\n");
  if (h == std::string::npos) return {std::string::npos, 0};
  const size_t begin = page.find("\n| key |", h);
  if (begin == std::string::npos) return {std::string::npos, 0};
  size_t end = begin + 1;
  while (end < page.size() && page[end] == '|') end = page.find('\n', end) + 1;
  return {begin + 1, end};
}

TEST(OptionDocs, EveryOptionTableIsTheSchemas) {
  const std::string path = testing_util::SourcePath("docs/mission_yaml.md");
  std::string page = testing_util::ReadFile(path);
  const bool regenerate = std::getenv("FLEETMAP_REGENERATE_DOCS") != nullptr;
  for (const Section& s : Sections()) {
    const auto [begin, end] = TableUnder(page, s.heading);
    ASSERT_NE(begin, std::string::npos) << s.heading << " has no table in " << path;
    if (regenerate) {
      page.replace(begin, end - begin, s.table);
      continue;
    }
    EXPECT_EQ(page.substr(begin, end - begin), s.table) << s.heading << " in " << path;
  }
  if (regenerate) std::ofstream(path, std::ios::binary) << page;
}

// The check above can fail: a changed range is seen.
TEST(OptionDocs, ATableThatDiffersFromItsSchemaIsFound) {
  std::string page = "### `grid`\n\n" + OptionTable(planning::GridOptions::Schema()) + "\nmore\n";
  auto [begin, end] = TableUnder(page, "### `grid`");
  EXPECT_EQ(page.substr(begin, end - begin), OptionTable(planning::GridOptions::Schema()));
  const size_t at = page.find("[0, 1)");
  ASSERT_NE(at, std::string::npos);
  page.replace(at, 6, "[0, 1]");
  std::tie(begin, end) = TableUnder(page, "### `grid`");
  EXPECT_NE(page.substr(begin, end - begin), OptionTable(planning::GridOptions::Schema()));
}

}  // namespace
}  // namespace fleetmap
