#include "planning/survey/fleet_plan.h"

#include <gtest/gtest.h>

#include "planning/survey/plan_timing.h"
#include "planning/survey/sorties.h"
#include "tests/support/generated_fields.h"

namespace fleetmap::planning {
namespace {

using mission::Utm;
using mission::WaypointAction;
using testing_support::kCentre;
using testing_support::MakeMission;
using testing_support::MakeVehicle;
using testing_support::Rect;

/// Two hummingbirds on one pack each, from the two ends of a 400 x 250 m
/// field (10 ha, of the 11 ha they can fly: a fair split fits).
mission::Mission TwoOnOnePack() {
  mission::Mission m = MakeMission(Rect(400, 250));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-200, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", kCentre + Utm(200, 0), m.frame));
  for (mission::Vehicle& v : m.fleet) v.batteries = 1;
  return m;
}

TEST(FleetPlan, AnAgentThatOverratesItselfIsCorrectedUntilEveryPlanFits) {
  const mission::Mission m = TwoOnOnePack();
  const CapacityScale overrated = {{"a", 1.6}};  // a thinks it can do 60 % more than it can
  // Without a second bargain a cannot fly its share on its pack.
  const FleetPlan once =
      PlanFleet(m, GridOptions{}, CoverageOptions{}, NegotiationOptions{}, {}, 1, overrated);
  ASSERT_TRUE(once.negotiation.ok()) << once.negotiation.message;
  EXPECT_TRUE(once.short_of_batteries);
  EXPECT_GT(once.survey.vehicles[0].photos_dropped, 0);

  const FleetPlan fp =
      PlanFleet(m, GridOptions{}, CoverageOptions{}, NegotiationOptions{}, {}, 6, overrated);
  ASSERT_TRUE(fp.negotiation.ok()) << fp.negotiation.message;
  EXPECT_GE(fp.bargains, 2);
  EXPECT_FALSE(fp.short_of_batteries) << fp.shortfall;
  ASSERT_FALSE(fp.events.empty());
  EXPECT_NE(fp.events[0].find("a's plan takes"), std::string::npos) << fp.events[0];
  // a's correction takes back most of its overrating; b's share grew.
  EXPECT_LT(fp.capacity_scale.at("a"), 1.6 * 0.8);
  EXPECT_GT(fp.negotiation.shares[1].area_m2, once.negotiation.shares[1].area_m2);
  for (const VehiclePlan& v : fp.survey.vehicles) {
    EXPECT_EQ(v.photos_dropped, 0) << v.id;
    EXPECT_EQ(v.sorties, 1) << v.id;
    EXPECT_LE(v.flight_time_s, v.endurance_s) << v.id;
  }
  // Every cell but the security strips between the two.
  EXPECT_EQ(fp.survey.sampled_cells, fp.survey.target_cells - fp.survey.security_cells);
}

TEST(FleetPlan, AFleetShortOfBatteriesSaysByHowMuch) {
  mission::Mission m = MakeMission(Rect(500, 300));  // 15 ha for two packs
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-300, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", kCentre + Utm(300, 0), m.frame));
  for (mission::Vehicle& v : m.fleet) v.batteries = 1;
  SurveyLimits partial;
  partial.allow_partial = true;
  const FleetPlan fp = PlanFleet(m, GridOptions{}, CoverageOptions{}, NegotiationOptions{}, partial);
  ASSERT_FALSE(fp.survey.vehicles.empty()) << fp.negotiation.message;
  EXPECT_TRUE(fp.short_of_batteries) << fp.negotiation.message;
  EXPECT_GT(fp.area_short_m2, 2e4);
  EXPECT_GT(fp.time_short_s, 300.0);
  EXPECT_NE(fp.shortfall.find(" min for "), std::string::npos) << fp.shortfall;
  EXPECT_LT(fp.survey.qos, 0.9);
  EXPECT_GT(fp.survey.qos, 0.3);
  // What is planned still fits the packs and ends at home.
  for (const VehiclePlan& v : fp.survey.vehicles) {
    EXPECT_EQ(v.sorties, 1);
    EXPECT_LE(v.flight_time_s, v.endurance_s + 1e-6) << v.id;
    EXPECT_EQ(v.flight.waypoints.back().action, WaypointAction::kLand);
  }
}

TEST(Sorties, EverySortieKeepsTheReserveAndThePhotosStayInOrder) {
  mission::Mission m = MakeMission(Rect(340, 200));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-200, 0), m.frame));
  m.fleet[0].batteries = 3;
  SurveyLimits limits;
  limits.battery_swap_s = 90.0;
  const FleetPlan one = PlanFleet(m, GridOptions{}, CoverageOptions{}, NegotiationOptions{}, limits);
  ASSERT_EQ(one.survey.vehicles.size(), 1u) << one.negotiation.message;
  const VehiclePlan& v = one.survey.vehicles[0];
  EXPECT_FALSE(one.short_of_batteries);
  ASSERT_GE(v.sorties, 2);
  EXPECT_LE(v.sorties, 3);
  ASSERT_EQ(static_cast<int>(v.sortie_time_s.size()), v.sorties);
  for (double t : v.sortie_time_s) EXPECT_LE(t, v.endurance_s);
  const std::vector<mission::FlightPlan> sorties = SortiesOf(v.flight);
  ASSERT_EQ(static_cast<int>(sorties.size()), v.sorties);
  int photos = 0;
  for (size_t k = 0; k < sorties.size(); ++k) {
    const auto& w = sorties[k].waypoints;
    EXPECT_EQ(w.front().action, WaypointAction::kTakeoff) << "sortie " << k + 1;
    EXPECT_EQ(w.back().action, WaypointAction::kLand) << "sortie " << k + 1;
    EXPECT_LT((w.back().utm - m.fleet[0].landing.utm).norm(), 1e-6);
    EXPECT_NEAR(PlannedDurationS(sorties[k]), v.sortie_time_s[k], 1e-6) << "sortie " << k + 1;
    photos += sorties[k].PhotoCount();
  }
  EXPECT_EQ(photos, v.cells);
  // The swap holds the vehicle on the ground between sorties.
  double swaps_s = 0.0;
  for (const mission::Waypoint& w : v.flight.waypoints) {
    if (w.action == WaypointAction::kLand) swaps_s += w.hold_s;
  }
  EXPECT_NEAR(swaps_s, 90.0 * (v.sorties - 1), 1e-9);
  EXPECT_NEAR(PlannedDurationS(v.flight), v.flight_time_s + swaps_s, 1e-6);
}

/// Six photos 20 m apart eastwards from a take-off at the first, at 30 m,
/// and a landing at `landing`.
mission::FlightPlan RowOfPhotos(const Utm& landing) {
  const mission::GeoFrame frame = mission::GeoFrame::ForZone(30, true);
  mission::FlightPlan row;
  row.speed_mps = 5.0;
  row.waypoints.push_back(mission::MakeWaypoint(frame, kCentre, 30.0, WaypointAction::kTakeoff, 0.0));
  for (int k = 0; k < 6; ++k) {
    row.waypoints.push_back(mission::MakeWaypoint(frame, kCentre + Utm(20.0 * k, 0), 30.0,
                                                  WaypointAction::kPhoto, 1.0));
  }
  row.waypoints.push_back(mission::MakeWaypoint(frame, landing, 30.0, WaypointAction::kLand, 0.0));
  return row;
}

// Issue 39's lower bound: a row of photos flown from a take-off at its
// first to a landing at its last is as short as any plan of them, so it
// meets the bound; the planned fleet flies within its bound's reach and
// never below it.
TEST(LowerBound, ARowOfPhotosMeetsItAndNoPlanFliesBelowIt) {
  const mission::FlightPlan row = RowOfPhotos(kCentre + Utm(100.0, 0));
  EXPECT_NEAR(LowerBoundS(row, 20.0), PlannedDurationS(row), 1e-9);
  EXPECT_LT(LowerBoundS(row, 10.0), PlannedDurationS(row) - 1.0);  // a finer grid bounds lower

  const FleetPlan fleet = PlanFleet(TwoOnOnePack(), GridOptions{}, CoverageOptions{},
                                    NegotiationOptions{}, SurveyLimits{});
  ASSERT_EQ(fleet.survey.vehicles.size(), 2u);
  for (const VehiclePlan& v : fleet.survey.vehicles) {
    EXPECT_GT(v.lower_bound_s, 0.5 * v.flight_time_s) << v.id;
    EXPECT_LE(v.lower_bound_s, v.flight_time_s + 1e-9) << v.id;
  }
}

// A flight the packs cut into sorties flies home and back for each: the
// bound counts the sorties no plan can avoid, and the plan still does not
// fly below it.
TEST(LowerBound, CountsTheSortiesThePacksForce) {
  const mission::FlightPlan row = RowOfPhotos(kCentre);
  const double one_s = LowerBoundS(row, 20.0);
  EXPECT_DOUBLE_EQ(LowerBoundS(row, 20.0, one_s), one_s);  // one pack holds it
  const double two_s = LowerBoundS(row, 20.0, 0.8 * one_s);
  EXPECT_GT(two_s, one_s + 20.0);  // a descent and a climb of 30 m at least
  EXPECT_GT(LowerBoundS(row, 20.0, 0.6 * one_s), two_s);  // more sorties
  // A pack that holds less than a descent and a climb bounds no sorties.
  EXPECT_DOUBLE_EQ(LowerBoundS(row, 20.0, 0.3 * one_s), one_s);

  mission::Mission m = MakeMission(Rect(340, 200));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-200, 0), m.frame));
  m.fleet[0].batteries = 3;
  const FleetPlan fp = PlanFleet(m, GridOptions{}, CoverageOptions{}, NegotiationOptions{},
                                 SurveyLimits{});
  ASSERT_EQ(fp.survey.vehicles.size(), 1u) << fp.negotiation.message;
  const VehiclePlan& v = fp.survey.vehicles[0];
  ASSERT_GE(v.sorties, 2);
  const double spacing_m = std::min(fp.survey.grid.cell_w_m, fp.survey.grid.cell_h_m);
  EXPECT_GT(v.lower_bound_s, LowerBoundS(v.flight, spacing_m) + 20.0);
  EXPECT_LE(v.lower_bound_s, v.flight_time_s + 1e-9);
}

}  // namespace
}  // namespace fleetmap::planning
