#include "reports/summary_json.h"

#include <cmath>

#include "mission/version.h"

namespace fleetmap::reports {
namespace {

using nlohmann::json;

/// Rounds for stable, readable JSON.
double R(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

}  // namespace

json MissionSummary(const mission::Mission& m) {
  return {{"name", m.name},
          {"seed", m.seed},
          {"fleetmap_version", kVersion},
          {"epsg", m.frame.epsg()},
          {"utm_zone", m.frame.ZoneName()},
          {"field_area_m2", R(m.field.NetAreaM2(), 2)},
          {"field_gross_area_m2", R(m.field.GrossAreaM2(), 2)},
          {"no_fly_zones", m.field.no_fly.size()},
          {"vehicles", m.fleet.size()}};
}

json NegotiationSummary(const planning::NegotiationResult& r) {
  json vehicles = json::array();
  for (const planning::VehicleShare& s : r.shares) {
    json v = {{"id", s.id},
              {"participated", s.participated},
              {"area_m2", R(s.area_m2, 2)},
              {"share", R(s.share, 6)},
              {"capacity_m2", R(s.capacity_m2, 2)}};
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
            {"time_s", R(r.time_s, 4)},
            {"simulated_time_s", R(r.simulated_time_s, 3)},
            {"axis_angle_deg", R(r.axis_angle_deg, 3)},
            {"union_fraction", R(union_fraction, 8)},
            {"overlap_m2", R(r.overlap_area_m2, 4)},
            {"events", r.events}}},
          {"vehicles", vehicles}};
}

}  // namespace fleetmap::reports
