#include "planning/survey/survey_plan.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "pipeline/config/config.h"
#include "planning/survey/detour.h"
#include "planning/survey/geofence.h"
#include "planning/survey/grid_angle_search.h"
#include "planning/survey/plan_export.h"
#include "mission/plane_geometry.h"
#include "planning/slab_geometry.h"
#include "tests/support/generated_fields.h"
#include "tests/test_util.h"

namespace fleetmap::planning {
namespace {

using mission::InsideRing;
using mission::PointSegmentDistanceM;
using mission::SegmentRingDistanceM;
using mission::Utm;
using testing_support::kCentre;
using testing_support::MakeMission;
using testing_support::MakeVehicle;
using testing_support::Rect;

struct Planned {
  pipeline::Config config;
  NegotiationResult negotiation;
  SurveyPlan survey;
};

// Negotiates and plans `m` with default options but `grid`.
SurveyPlan PlanFleet(const mission::Mission& m, const GridOptions& grid) {
  const NegotiationResult n = Negotiate(m, grid, NegotiationOptions{});
  EXPECT_TRUE(n.ok()) << n.message;
  return PlanSurvey(m, n, grid, CoverageOptions{}, 0.2);
}

Planned PlanBelmonte(Separation separation) {
  Planned p{pipeline::LoadConfig(testing_util::SourcePath("datasets/belmonte/paper_grid.yaml")),
            {}, {}};
  p.config.grid.separation = separation;
  p.negotiation = Negotiate(p.config.mission, p.config.grid, p.config.negotiation);
  p.survey = PlanSurvey(p.config.mission, p.negotiation, p.config.grid, p.config.coverage,
                        p.config.negotiation.reserve_fraction);
  return p;
}

TEST(SurveyPlan, BelmonteOnThePapersGridMatchesOrBeatsTablesIIAndVI) {
  const Planned p = PlanBelmonte(Separation::kStrips);
  const SurveyPlan& s = p.survey;
  EXPECT_EQ(s.grid.rows, 10);
  EXPECT_EQ(s.grid.cols, 10);
  EXPECT_NEAR(s.grid.cell_w_m, 32.7, 0.5);  // seed §5.3.1: 32.7 x 20 m
  EXPECT_NEAR(s.grid.cell_h_m, 20.0, 1.0);
  EXPECT_NEAR(s.target_cells, 65, 5);       // seed: 65 target cells
  EXPECT_NEAR(s.security_cells, 12, 6);     // seed: 12 security cells
  EXPECT_GE(s.qos, 0.72);                   // seed Table II: 72 %
  EXPECT_LE(s.total_turns, 37);             // seed Table II: 37 turns
  ASSERT_EQ(s.vehicles.size(), 3u);
  for (const VehiclePlan& v : s.vehicles) {
    EXPECT_GT(v.cells, 0) << v.id;
    EXPECT_TRUE(v.search_complete) << v.id;
    EXPECT_LE(v.flight_time_s, v.endurance_s) << v.id;
  }
  EXPECT_GE(s.min_separation_m, p.config.grid.min_separation_m);
}

/// Plans `dataset` with `angle_deg: auto`, then on each candidate grid: the
/// plan kept photographs as much as the best (within a point); of those
/// that do, it is done within 2 % of the soonest, and none done that soon
/// takes fewer turns.
SurveyPlan ExpectAutoAngleIsTheBestCandidate(const std::string& dataset) {
  const pipeline::Config c = pipeline::LoadConfig(testing_util::SourcePath(dataset));
  const NegotiationResult n = Negotiate(c.mission, c.grid, c.negotiation);
  const SurveyPlan chosen =
      PlanSurvey(c.mission, n, c.grid, c.coverage, c.negotiation.reserve_fraction);
  std::vector<SurveyPlan> fixed_plans;
  bool found = false;
  for (double a : CandidateGridAngles(c.mission.field, c.mission.field.Flyable())) {
    GridOptions fixed = c.grid;
    fixed.angle_deg = a * 180.0 / std::numbers::pi;
    fixed_plans.push_back(
        PlanSurvey(c.mission, n, fixed, c.coverage, c.negotiation.reserve_fraction));
    found = found || std::abs(fixed_plans.back().grid.angle_rad - chosen.grid.angle_rad) < 1e-9;
  }
  EXPECT_GE(fixed_plans.size(), 2u);
  EXPECT_TRUE(found) << dataset << ": the chosen angle is none of the candidates";
  double best_qos = 0.0, soonest = 1e300;
  for (const SurveyPlan& s : fixed_plans) best_qos = std::max(best_qos, s.qos);
  for (const SurveyPlan& s : fixed_plans) {
    if (s.qos >= best_qos - 0.01) soonest = std::min(soonest, FleetDoneS(s));
  }
  EXPECT_GE(chosen.qos, best_qos - 0.01) << dataset;
  EXPECT_LE(FleetDoneS(chosen), soonest * 1.02) << dataset;
  for (const SurveyPlan& s : fixed_plans) {
    if (s.qos >= best_qos - 0.01 && FleetDoneS(s) <= soonest * 1.02) {
      EXPECT_GE(s.total_turns, chosen.total_turns) << dataset << ", angle " << s.grid.angle_rad;
    }
  }
  return chosen;
}

TEST(SurveyPlan, AutoAngleKeepsTheBestPlanOfItsCandidateGrids) {
  // Mendoza: the grid estimated to fly shortest puts 3 points more of the
  // field under the security strips (QoS 88.6 % against 91.6 %). The longest
  // flight taking off first brings the fleet's done time from 1 500 s (fleet
  // order) to 1 325 s.
  const SurveyPlan mendoza = ExpectAutoAngleIsTheBestCandidate("datasets/mendoza_pivots/mission.yaml");
  EXPECT_GT(mendoza.qos, 0.91);
  EXPECT_LT(FleetDoneS(mendoza), 1400.0);
  // La Mancha: the grid with the fewest row runs (what auto chose before
  // 2026-12) is done in 2 230 s; in fleet order the best grid waits 276 s
  // for u4's take-off and is done in 1 814 s, with the longest first 1 632 s.
  const SurveyPlan lamancha = ExpectAutoAngleIsTheBestCandidate("datasets/lamancha_large/mission.yaml");
  EXPECT_LT(FleetDoneS(lamancha), 1700.0);
}

TEST(SurveyPlan, TurnsObjectivePlansFewerTurnsThanTheSweepOnItsGrid) {
  // Mendoza under `coverage.objective: turns`: at least 15 % fewer turns
  // than the boustrophedon on the same grid, and fewer than the default
  // objective (flight time), which takes 87; photographing as much.
  pipeline::Config c = pipeline::LoadConfig(testing_util::SourcePath("datasets/mendoza_pivots/mission.yaml"));
  const NegotiationResult n = Negotiate(c.mission, c.grid, c.negotiation);
  const SurveyPlan fast = PlanSurvey(c.mission, n, c.grid, c.coverage, c.negotiation.reserve_fraction);
  c.coverage.objective = CoverageObjective::kTurns;
  const SurveyPlan few = PlanSurvey(c.mission, n, c.grid, c.coverage, c.negotiation.reserve_fraction);
  GridOptions same_grid = c.grid;
  same_grid.angle_deg = few.grid.angle_rad * 180.0 / std::numbers::pi;
  CoverageOptions sweep = c.coverage;
  sweep.planner = PlannerChoice::kSweep;
  const SurveyPlan swept = PlanSurvey(c.mission, n, same_grid, sweep, c.negotiation.reserve_fraction);
  EXPECT_LT(few.total_turns, fast.total_turns);
  EXPECT_LE(few.total_turns, 0.85 * swept.total_turns)
      << few.total_turns << " turns against the sweep's " << swept.total_turns;
  EXPECT_GE(few.qos, fast.qos - 0.01);
  // The plans' flight times stay true flight times (the turns' weight is
  // only in the planners' choices): 1 980 s to be done against 1 500 s.
  EXPECT_LT(FleetDoneS(few), 1.4 * FleetDoneS(fast));
  EXPECT_GT(FleetDoneS(few), FleetDoneS(fast));
}

TEST(SurveyPlan, PhotosStayInsideTheVehiclesOwnShare) {
  const Planned p = PlanBelmonte(Separation::kStrips);
  for (size_t i = 0; i < p.survey.vehicles.size(); ++i) {
    const VehiclePlan& v = p.survey.vehicles[i];
    for (const mission::Waypoint& w : v.flight.waypoints) {
      if (w.action != mission::WaypointAction::kPhoto) continue;
      EXPECT_EQ(DistanceToPolygons(w.utm, p.negotiation.shares[i].area), 0.0) << v.id;
    }
    EXPECT_EQ(v.flight.waypoints.front().action, mission::WaypointAction::kTakeoff);
    EXPECT_EQ(v.flight.waypoints.back().action, mission::WaypointAction::kLand);
    EXPECT_EQ(v.flight.PhotoCount(), v.cells);
  }
}

TEST(SurveyPlan, AltitudeSeparationSamplesNearlyEverything) {
  const Planned p = PlanBelmonte(Separation::kAltitude);
  EXPECT_EQ(p.survey.security_cells, 0);
  EXPECT_GE(p.survey.qos, 0.99);
  EXPECT_GE(p.survey.min_separation_m, p.config.grid.min_separation_m);
  // Distinct layers at least min_separation_m apart.
  std::vector<double> alts;
  for (const VehiclePlan& v : p.survey.vehicles) alts.push_back(v.altitude_m);
  std::sort(alts.begin(), alts.end());
  for (size_t i = 1; i < alts.size(); ++i) {
    EXPECT_GE(alts[i] - alts[i - 1], p.config.grid.min_separation_m - 1e-9);
  }
}

TEST(SurveyPlan, VehiclesSharingASiteTakeOffInTurn) {
  mission::Mission m = MakeMission(Rect(300, 200));
  const Utm site = kCentre + Utm(-180, 0);
  m.fleet.push_back(MakeVehicle("a", "hummingbird", site, m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", site, m.frame));
  GridOptions grid;
  const SurveyPlan s = PlanFleet(m, grid);
  EXPECT_GT(s.vehicles[1].flight.start_delay_s, 0.0);
  EXPECT_GE(s.min_separation_m, grid.min_separation_m);
}

// Every leg of every flight keeps grid.no_fly_margin_m from each no-fly
// zone, or what its own ends keep when that is less (the Detour rule).
::testing::AssertionResult LegsKeepClear(const mission::Mission& m, const SurveyPlan& s,
                                          double margin_m) {
  for (const VehiclePlan& v : s.vehicles) {
    const auto& w = v.flight.waypoints;
    for (size_t i = 1; i < w.size(); ++i) {
      for (const mission::NoFlyZone& z : m.field.no_fly) {
        const std::vector<mission::Polygon> zone = {{z.ring, {}}};
        const double need =
            std::min(margin_m, kEndClearanceShare * std::min(DistanceToPolygons(w[i - 1].utm, zone),
                                                             DistanceToPolygons(w[i].utm, zone)));
        const double d = SegmentRingDistanceM(w[i - 1].utm, w[i].utm, z.ring);
        if (d <= 0 || d < need - 1e-6) {
          return ::testing::AssertionFailure()
                 << v.id << " leg " << i << " comes " << d << " m from " << z.name << " (needs "
                 << need << " m)";
        }
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(SurveyPlan, DisconnectedSubAreaIsJoinedAndNamedInAWarning) {
  // A no-fly band across the whole field splits it in two.
  mission::Mission m = MakeMission(Rect(300, 200));
  m.field.no_fly.push_back({"canal", Rect(320, 20)});
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-180, 0), m.frame));
  GridOptions grid;
  const SurveyPlan s = PlanFleet(m, grid);
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_EQ(s.vehicles[0].parts.size(), 2u);
  bool warned = false;
  for (const std::string& w : s.warnings) {
    warned = warned || (w.find("a: its sub-area is in 2 parts") != std::string::npos &&
                        w.find("r0c") != std::string::npos);
  }
  EXPECT_TRUE(warned);
  EXPECT_GT(s.no_fly_cells, 0);
  // Going from one part to the other flies round the canal's ends, 10 m
  // outside the field.
  EXPECT_GT(s.vehicles[0].detour_waypoints, 0);
  EXPECT_TRUE(LegsKeepClear(m, s, grid.no_fly_margin_m));
  // No photo over the canal.
  for (const mission::Waypoint& w : s.vehicles[0].flight.waypoints) {
    if (w.action == mission::WaypointAction::kPhoto) {
      EXPECT_GT(std::abs(w.utm.y() - kCentre.y()), 10.0);
    }
  }
}

TEST(SurveyPlan, LegsPastAPondKeepTheMargin) {
  // A pond between the take-off site and the far side of the field.
  mission::Mission m = MakeMission(Rect(300, 200));
  m.field.no_fly.push_back({"pond", Rect(40, 120, kCentre + Utm(-60, 0))});
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-180, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "ar100", kCentre + Utm(-180, 10), m.frame));
  GridOptions grid;
  grid.no_fly_margin_m = 8.0;
  const SurveyPlan s = PlanFleet(m, grid);
  EXPECT_TRUE(LegsKeepClear(m, s, grid.no_fly_margin_m));
}

TEST(SurveyPlan, ATakeOffSiteInsideANoFlyZoneIsAClearError) {
  mission::Mission m = MakeMission(Rect(300, 200));
  m.field.no_fly.push_back({"pond", Rect(40, 40, kCentre + Utm(-100, 0))});
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-100, 5), m.frame));
  GridOptions grid;
  try {
    PlanFleet(m, grid);
    FAIL() << "expected an error";
  } catch (const fleetmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("is inside the no-fly zone 'pond'"), std::string::npos)
        << e.what();
  }
}

TEST(SurveyPlan, StripsThatPhotosCannotSpanAreAWarning) {
  // Across a one-cell strip the photo centres are two cells apart: with 40 %
  // overlap the footprints leave a gap, with 60 % they overlap.
  mission::Mission m = MakeMission(Rect(300, 200));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-180, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", kCentre + Utm(180, 0), m.frame));
  auto warned = [&](double side_overlap) {
    GridOptions grid;
    grid.side_overlap = side_overlap;
    const SurveyPlan s = PlanFleet(m, grid);
    EXPECT_GT(s.security_cells, 0);
    for (const std::string& w : s.warnings) {
      if (w.find("photos on the two sides of a security strip may not overlap") == 0) return true;
    }
    return false;
  };
  EXPECT_TRUE(warned(0.4));
  EXPECT_FALSE(warned(0.6));
}

TEST(SurveyPlan, GridBeyondTheCellLimitIsAClearError) {
  mission::Mission m = MakeMission(Rect(300, 200));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-180, 0), m.frame));
  GridOptions grid;
  grid.max_cells = 100;
  const NegotiationResult n = Negotiate(m, grid, NegotiationOptions{});
  try {
    PlanSurvey(m, n, grid, CoverageOptions{}, 0.2);
    FAIL() << "expected an error";
  } catch (const fleetmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds grid.max_cells = 100"), std::string::npos)
        << e.what();
  }
}

TEST(PlanExport, QgcPlanHasTakeoffCameraTriggersAndLanding) {
  const Planned p = PlanBelmonte(Separation::kStrips);
  const VehiclePlan& v = p.survey.vehicles[0];
  const auto plan = nlohmann::json::parse(QgcPlan(v, 5.0, Geofence{}));
  EXPECT_EQ(plan["fileType"], "Plan");
  EXPECT_EQ(plan["version"], 1);
  const auto& items = plan["mission"]["items"];
  EXPECT_EQ(items.front()["command"], 22);
  EXPECT_EQ(items.back()["command"], 21);
  int triggers = 0, id = 0;
  for (const auto& it : items) {
    EXPECT_EQ(it["doJumpId"], ++id);
    EXPECT_EQ(it["params"].size(), 7u);
    triggers += it["command"] == 2000;
  }
  EXPECT_EQ(triggers, v.cells);
  EXPECT_EQ(plan["mission"]["plannedHomePosition"].size(), 3u);
}

TEST(PlanExport, TheGeofenceHoldsEveryWaypointAndExcludesTheNoFlyZones) {
  // What PX4 checks before it flies a mission: every item inside the
  // inclusion fence and outside every exclusion.
  mission::Mission m = MakeMission(Rect(300, 200));
  m.field.no_fly.push_back({"pond", Rect(40, 120, kCentre + Utm(-60, 0))});
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-180, 0), m.frame));
  GridOptions grid;
  const SurveyPlan s = PlanFleet(m, grid);
  ASSERT_EQ(s.vehicles.size(), 1u);
  const VehiclePlan& v = s.vehicles[0];
  const auto plan = nlohmann::json::parse(
      QgcPlan(v, 5.0, FenceFor(v, m.field, m.frame, grid.fence_margin_m)));
  const auto& fence = plan["geoFence"];
  EXPECT_EQ(fence["version"], 2);
  ASSERT_EQ(fence["polygons"].size(), 2u);
  std::vector<mission::Ring> rings;
  for (const auto& p : fence["polygons"]) {
    EXPECT_EQ(p["version"], 1);
    ASSERT_GE(p["polygon"].size(), 3u);
    mission::Ring r;
    for (const auto& c : p["polygon"]) {
      r.push_back(m.frame.ToUtm({c[0].get<double>(), c[1].get<double>()}));
    }
    rings.push_back(r);
  }
  EXPECT_TRUE(fence["polygons"][0]["inclusion"].get<bool>());
  EXPECT_FALSE(fence["polygons"][1]["inclusion"].get<bool>());
  int positions = 0;
  for (const auto& it : plan["mission"]["items"]) {
    if (it["frame"] != 3) continue;
    const Utm p = m.frame.ToUtm({it["params"][4].get<double>(), it["params"][5].get<double>()});
    ++positions;
    EXPECT_TRUE(InsideRing(p, rings[0]));
    // Well inside: the fence is the flight's hull grown by 20 m.
    double to_edge = 1e300;
    for (size_t i = 0; i < rings[0].size(); ++i) {
      to_edge = std::min(to_edge, PointSegmentDistanceM(p, rings[0][i], rings[0][(i + 1) % rings[0].size()]));
    }
    EXPECT_GT(to_edge, 0.9 * grid.fence_margin_m);
    EXPECT_FALSE(InsideRing(p, rings[1]));
  }
  EXPECT_EQ(positions, static_cast<int>(v.flight.waypoints.size()));
  const auto& rally = plan["rallyPoints"]["points"];
  ASSERT_EQ(rally.size(), 1u);
  EXPECT_EQ(rally[0].size(), 3u);
  EXPECT_NEAR(rally[0][2].get<double>(), v.altitude_m, 0.01);
}

TEST(PlanExport, WaypointsCsvHasOneLinePerWaypoint) {
  const Planned p = PlanBelmonte(Separation::kStrips);
  const std::string csv = WaypointsCsv(p.survey);
  size_t waypoints = 0;
  for (const VehiclePlan& v : p.survey.vehicles) waypoints += v.flight.waypoints.size();
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), waypoints + 1);
  EXPECT_EQ(csv.rfind("vehicle,seq,lat,lon,alt_m,action,hold_s,time_s\n", 0), 0u);
}

}  // namespace
}  // namespace fleetmap::planning
