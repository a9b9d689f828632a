// The seed's flight metrics recomputed from the log a user gets.
#include "reports/flight_tables.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control_sim/flight.h"
#include "pipeline/config/config.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/survey_plan.h"
#include "tests/test_util.h"

namespace fleetmap::reports {
namespace {

/// flight/<id>.csv as columns by name.
std::map<std::string, std::vector<std::string>> Columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<std::string>> cols;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    for (size_t k = 0; k < names.size() && std::getline(r, cell, ','); ++k) cols[names[k]].push_back(cell);
  }
  return cols;
}

// Issue 38: TE, T̄E, TC, TL, TM, P, PE and HE from flight/<id>.csv by the
// paper's formulas (Tables VII-VIII) give the summary's values to 0.1 %.
// Logged every physics step, so that each row is one step of its phase.
TEST(FlightCsv, ThePapersMetricsRecomputedFromTheLogMatchTheSummary) {
  pipeline::Config c = pipeline::LoadConfig(testing_util::SourcePath("tests/data/belmonte_small.yaml"));
  c.simulation.log_rate_hz = c.simulation.physics_rate_hz;
  const auto neg = planning::Negotiate(c.mission, c.grid, c.negotiation);
  const planning::SurveyPlan plan =
      planning::PlanSurvey(c.mission, neg, c.grid, c.coverage, c.negotiation.reserve_fraction);
  std::vector<mission::FlightPlan> plans;
  for (const auto& v : plan.vehicles) plans.push_back(v.flight);
  const control_sim::FleetFlight fleet =
      control_sim::FlyFleet(c.mission, plans, c.simulation, c.negotiation.reserve_fraction);
  const nlohmann::json summary = FlightSummary(fleet);
  ASSERT_EQ(summary["vehicles"].size(), fleet.vehicles.size());
  const double dt = 1.0 / c.simulation.log_rate_hz;
  for (size_t i = 0; i < fleet.vehicles.size(); ++i) {
    const nlohmann::json& m = summary["vehicles"][i];
    SCOPED_TRACE(m["id"].get<std::string>());
    auto cols = Columns(FlightCsv(fleet.vehicles[i], c.mission.frame));
    const std::vector<std::string>& phase = cols["phase"];
    auto num = [&](const char* col, size_t k) { return std::stod(cols[col][k]); };
    double te = 0, hover = 0, grounded = 0, err = 0, alt = 0, ref_alt = 0, path = 0;
    long flown = 0;
    for (size_t k = 0; k < phase.size(); ++k) {
      if (phase[k] == "leg") te += dt;
      if (phase[k] == "hover") hover += dt;
      if (phase[k] == "ground" || phase[k] == "swap") grounded += dt;
      if (phase[k] == "leg" || phase[k] == "hover") {
        err += num("error_m", k);
        alt += num("alt_m", k);
        ref_alt = num("ref_alt_m", k);
        ++flown;
      }
    }
    // P over every tenth row: at every step the CSV's millimetres add noise.
    for (size_t k = 10; k < phase.size(); k += 10) {
      path += std::hypot(num("x_m", k) - num("x_m", k - 10), num("y_m", k) - num("y_m", k - 10),
                         num("alt_m", k) - num("alt_m", k - 10));
    }
    ASSERT_GT(flown, 0);
    const double tc = te + hover, tl = m["setup_time_s"].get<double>() + grounded;
    auto near = [](double got, const nlohmann::json& want, const char* what) {
      EXPECT_NEAR(got, want.get<double>(), 1e-3 * std::abs(want.get<double>()) + 1e-3) << what;
    };
    near(te, m["effective_time_s"], "TE");
    near(hover, m["hover_time_s"], "T̄E");
    near(tc, m["coverage_time_s"], "TC = TE + T̄E");
    near(tl, m["grounded_time_s"], "TL");
    near(tl + tc, m["mission_time_s"], "TM = TL + TC");
    near(path, m["path_length_m"], "P");
    near(100 * (err / flown) / ref_alt, m["position_error_pct"], "PE");
    near(alt / flown, m["mean_altitude_m"], "h̄");
    // HE is a few hundredths of a percent here: to a thousandth of a point.
    EXPECT_NEAR(100 * std::abs(alt / flown - ref_alt) / ref_alt,
                m["altitude_error_pct"].get<double>(), 1e-3) << "HE";
  }
}

}  // namespace
}  // namespace fleetmap::reports
