// The report's page, from summaries made by hand: what it compares with,
// and where.
#include "reports/html_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace fleetmap::reports {
namespace {

using nlohmann::json;

// A mission's summary with one vehicle, on the paper's field or not.
ReportInputs Inputs(const json& paper_reference) {
  ReportInputs in;
  in.title = "fleetmap report: test";
  in.timing = json::object();
  in.summary = {
      {"mission", {{"field_area_m2", 1e4}, {"vehicles", 1}, {"paper_reference", paper_reference}}},
      {"planning",
       {{"negotiation", {{"rounds", 3}, {"messages", 6}, {"bytes", 100}}},
        {"total_turns", 11},
        {"boustrophedon_turns", 17},
        {"qos", 0.9},
        {"vehicles", json::array({{{"id", "q1"}, {"turns", 11}, {"boustrophedon_turns", 17}}})}}},
      {"flight",
       {{"vehicles", json::array({{{"id", "q1"},
                                   {"position_error_pct", 5.31},
                                   {"position_error_estimate_pct", 1.87}}})}}}};
  in.table_a1 = json::array();
  const std::pair<const char*, double> pe_at_10[] = {
      {"pid", 1.61}, {"pid_ff", 0.43}, {"backstepping", 0.47}, {"backstepping_fst", 0.48}};
  for (const auto& [c, pe] : pe_at_10) {
    in.table_a1.push_back({{"controller", c}, {"speed_mps", 10.0}, {"pe_pct", pe}});
  }
  return in;
}

bool Has(const std::string& page, const std::string& s) { return page.find(s) != std::string::npos; }

// On Mendoza or La Mancha, "paper UAV 1-3" sat among unrelated vehicles and
// Table II's field-1 row was shown for a field that is not field 1.
TEST(HtmlReport, ThePapersRowsAreShownOnlyForThePapersField) {
  const std::string other = HtmlReport(Inputs(nullptr));
  for (const char* row : {"paper, field 1", "paper UAV", "paper PID", "paper backstepping"}) {
    EXPECT_FALSE(Has(other, row)) << row;
  }
  // fleetmap's own baselines instead.
  EXPECT_TRUE(Has(other, "boustrophedon, same grid and shares</td><td>-</td><td>-</td><td>-</td>"
                         "<td>-</td><td>17</td>"));
  EXPECT_TRUE(Has(other, "fleetmap pid"));
  EXPECT_TRUE(Has(other, "fleetmap backstepping_fst"));

  const std::string belmonte = HtmlReport(Inputs("belmonte"));
  for (const char* row : {"paper, field 1", "paper UAV 1", "paper PID", "paper backstepping"}) {
    EXPECT_TRUE(Has(belmonte, row)) << row;
  }
  EXPECT_FALSE(Has(belmonte, "paper UAV 2")) << "one vehicle, one paper row";
}

// PE against the truth and from the vehicle's own log, the paper's PE
// (Table VII, UAV 1: 2.3 %) under the second.
TEST(HtmlReport, PositionErrorIsGivenAgainstTheTruthAndFromTheLogBesideThePapers) {
  const std::string page = HtmlReport(Inputs("belmonte"));
  EXPECT_TRUE(Has(page, "<th>PE vs truth (%)</th><th>PE from its log (%)</th>"));
  EXPECT_TRUE(Has(page, "<td>5.31</td><td>1.87</td>"));
  // paper UAV 1: h 20.67, HE 3.35, V -, VW 13 (base), PE vs truth -, PE 2.3
  EXPECT_TRUE(Has(page, "<td>paper UAV 1</td><td>20.67</td><td>3.35</td><td>-</td>"
                        "<td>13 (base)</td><td>-</td><td>2.3</td>"));
}

// Table A.1 as an ablation: four rows, each adding one thing, and what the
// figures say, here that backstepping+FST does not beat PID given the same
// feed-forward.
TEST(HtmlReport, TableA1IsAnAblationThatSaysWhatEachRowAdds) {
  ReportInputs in = Inputs(nullptr);
  in.table_a1.push_back(
      {{"controller", "pid_ff"}, {"attitude_rate_hz", 30.0}, {"speed_mps", 10.0}, {"pe_pct", 0.44}});
  const std::string page = HtmlReport(in);
  for (const char* row : {"fleetmap pid<", "fleetmap pid_ff<", "fleetmap backstepping<",
                          "fleetmap backstepping_fst<"}) {
    EXPECT_TRUE(Has(page, row)) << row;
  }
  // The rows without a rate are 400 Hz (a folder from before the rates);
  // the 30 Hz rows come after them.
  EXPECT_TRUE(Has(page, "<td>fleetmap pid_ff</td><td>400 Hz</td><td>- %</td><td>- %</td><td>0.43 %</td>"));
  EXPECT_TRUE(Has(page, "<td>fleetmap pid_ff</td><td>30 Hz</td><td>- %</td><td>- %</td><td>0.44 %</td>"));
  EXPECT_LT(page.find("<td>400 Hz</td>"), page.find("<td>30 Hz</td>"));
  EXPECT_TRUE(Has(page, "against pid_ff, the attitude law"));
  EXPECT_TRUE(Has(page, "At 10 m/s the feed-forward takes PID from 1.61 to 0.43 %"));
  EXPECT_TRUE(Has(page, "Backstepping+FST does not beat PID with the same feed-forward here"));
}

}  // namespace
}  // namespace fleetmap::reports
