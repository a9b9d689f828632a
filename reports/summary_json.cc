#include "reports/summary_json.h"

#include <cmath>
#include <numbers>

#include "reports/rounding.h"

#include "core/version.h"

namespace fleetmap::reports {
namespace {

using nlohmann::json;

}  // namespace

json MissionSummary(const mission::Mission& m) {
  return {{"name", m.name},
          {"seed", m.seed},
          {"fleetmap_version", kVersion},
          {"epsg", m.frame.epsg()},
          {"utm_zone", m.frame.ZoneName()},
          {"field_area_m2", Round(m.field.NetAreaM2(), 2)},
          {"field_gross_area_m2", Round(m.field.GrossAreaM2(), 2)},
          {"no_fly_zones", m.field.no_fly.size()},
          {"vehicles", m.fleet.size()},
          {"paper_reference", m.paper_reference.empty() ? json(nullptr) : json(m.paper_reference)}};
}

json NegotiationSummary(const planning::NegotiationResult& r) {
  json vehicles = json::array();
  for (const planning::VehicleShare& s : r.shares) {
    json v = {{"id", s.id},
              {"participated", s.participated},
              {"area_m2", Round(s.area_m2, 2)},
              {"share", Round(s.share, 6)},
              {"capacity_m2", Round(s.capacity_m2, 2)},
              {"utility", Round(s.utility, 1)}};
    if (!s.note.empty()) v["note"] = s.note;
    vehicles.push_back(v);
  }
  const double union_fraction =
      r.field_area_m2 > 0 ? r.union_area_m2 / r.field_area_m2 : 0.0;
  return {{"negotiation",
           {{"status", planning::ToString(r.status)},
            {"message", r.message},
            {"rounds", r.rounds},
            {"messages", r.messages},
            {"bytes", r.bytes},
            {"restarts", r.restarts},
            {"simulated_time_s", Round(r.simulated_time_s, 3)},
            {"axis_angle_deg", Round(r.axis_angle_deg, 3)},
            {"union_fraction", Round(union_fraction, 8)},
            {"overlap_m2", Round(r.overlap_area_m2, 4)},
            {"events", r.events}}},
          {"vehicles", vehicles}};
}

void AddSurveySummary(const planning::SurveyPlan& plan, json* planning) {
  const planning::Grid& g = plan.grid;
  json& p = *planning;
  p["qos"] = Round(plan.qos, 6);
  p["grid"] = {{"rows", g.rows},
               {"cols", g.cols},
               {"cell_w_m", Round(g.cell_w_m, 3)},
               {"cell_h_m", Round(g.cell_h_m, 3)},
               {"angle_deg", Round(g.angle_rad * 180.0 / std::numbers::pi, 3)},
               {"target_cells", plan.target_cells},
               {"sampled_cells", plan.sampled_cells},
               {"security_cells", plan.security_cells},
               {"no_fly_cells", plan.no_fly_cells}};
  // The fleet's bound is its longest vehicle's, given the split; its done
  // time counts the start delays too.
  double bound_s = 0.0;
  for (const planning::VehiclePlan& vp : plan.vehicles) bound_s = std::max(bound_s, vp.lower_bound_s);
  p["done_time_s"] = Round(planning::FleetDoneS(plan), 1);
  p["lower_bound_s"] = Round(bound_s, 1);
  p["plan_to_bound"] = bound_s > 0 ? json(Round(planning::FleetDoneS(plan) / bound_s, 3)) : json();
  p["total_turns"] = plan.total_turns;
  p["boustrophedon_turns"] = plan.total_boustrophedon_turns;
  p["min_separation_m"] = RoundOrNull(plan.min_separation_m, 2);
  p["min_separation_with_margin_m"] = RoundOrNull(plan.min_separation_with_margin_m, 2);
  p["warnings"] = plan.warnings;
  for (json& v : p["vehicles"]) {
    for (const planning::VehiclePlan& vp : plan.vehicles) {
      if (vp.id != v["id"]) continue;
      std::string reasons;
      for (const std::string& r : vp.reasons) reasons += (reasons.empty() ? "" : "; ") + r;
      v["altitude_m"] = Round(vp.altitude_m, 2);
      v["cells"] = vp.cells;
      v["turns"] = vp.turns;
      v["revisits"] = vp.revisits;
      v["boustrophedon_turns"] = vp.boustrophedon_turns;
      v["detour_waypoints"] = vp.detour_waypoints;
      v["path_length_m"] = Round(vp.path_length_m, 2);
      v["planner"] = vp.planner;
      v["planner_reason"] = reasons;
      v["search_complete"] = vp.search_complete;
      v["flight_time_s"] = Round(vp.flight_time_s, 1);
      v["lower_bound_s"] = Round(vp.lower_bound_s, 1);
      v["plan_to_bound"] = vp.lower_bound_s > 0 ? json(Round(vp.flight_time_s / vp.lower_bound_s, 3)) : json();
      v["endurance_s"] = Round(vp.endurance_s, 1);
      v["batteries"] = vp.batteries;
      v["sorties"] = vp.sorties;
      json sortie_times = json::array();
      for (double t : vp.sortie_time_s) sortie_times.push_back(Round(t, 1));
      v["sortie_time_s"] = sortie_times;
      v["cells_beyond_batteries"] = vp.photos_dropped;
      v["waypoints"] = vp.flight.waypoints.size();
      v["start_delay_s"] = Round(vp.flight.start_delay_s, 1);
    }
  }
}

json PlanningTiming(const planning::NegotiationResult& negotiation,
                    const planning::SurveyPlan& plan) {
  json vehicles = json::object();
  for (const planning::VehiclePlan& vp : plan.vehicles) {
    vehicles[vp.id] = Round(vp.planning_time_s, 4);
  }
  return {{"negotiation_s", Round(negotiation.time_s, 4)},
          {"coverage_s", Round(plan.planning_time_s, 4)},
          {"vehicle_coverage_s", vehicles}};
}

}  // namespace fleetmap::reports
