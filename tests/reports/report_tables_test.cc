// The CSV tables of the report.
#include "reports/report_tables.h"

#include "reports/flight_tables.h"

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

// Table A.1 at two attitude rates: each row keeps its rate through the CSV;
// a folder's file from before the rates reads as 400 Hz.
TEST(ReportTables, TableA1RowsKeepTheirAttitudeRate) {
  control_sim::TableA1Row a, b;
  a.controller = b.controller = "pid";
  a.attitude_rate_hz = 400.0;
  b.attitude_rate_hz = 30.0;
  a.speed_mps = b.speed_mps = 10.0;
  a.pe_pct = 1.61;
  b.pe_pct = 1.62;
  const nlohmann::json rows = TableA1FromCsv(TableA1Csv({a, b}));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1]["attitude_rate_hz"], 30.0);
  EXPECT_EQ(rows[1]["pe_pct"], 1.62);
  EXPECT_EQ(rows[1]["speed_mps"], 10.0);
  const nlohmann::json old = TableA1FromCsv("controller,speed_mps,pe_pct\npid,10.0,1.610\n");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0]["attitude_rate_hz"], 400.0);
  EXPECT_EQ(old[0]["pe_pct"], 1.61);
}

}  // namespace
}  // namespace fleetmap::reports
