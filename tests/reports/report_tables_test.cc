// The CSV tables of the report.
#include "reports/report_tables.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace fleetmap::reports {
namespace {

// A value with a comma or a quote is one field, quoted as RFC 4180 asks:
// pyramid_reason's commas split its row into four columns before.
TEST(ReportTables, AValueWithACommaOrAQuoteIsOneQuotedField) {
  const nlohmann::json summary = {
      {"mosaic", {{"pyramid_reason", "groups far apart in scale, 8 levels"},
                  {"note", "a \"quoted\" word"},
                  {"photos_registered", 8}}}};
  const std::string csv = MosaicQualityCsv(summary);
  EXPECT_NE(csv.find("\npyramid_reason,\"groups far apart in scale, 8 levels\"\n"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\nnote,\"a \"\"quoted\"\" word\"\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nphotos_registered,8\n"), std::string::npos) << csv;
}

}  // namespace
}  // namespace fleetmap::reports
