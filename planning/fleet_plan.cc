#include "planning/fleet_plan.h"

#include <algorithm>
#include <cmath>

#include "mission/text_format.h"

namespace fleetmap::planning {
namespace {

/// Some vehicle cannot fly its plan on its packs.
bool AnyShort(const SurveyPlan& s) {
  for (const VehiclePlan& v : s.vehicles) {
    if (v.photos_dropped > 0) return true;
  }
  return false;
}

const VehicleShare* ShareOf(const NegotiationResult& n, const std::string& id) {
  for (const VehicleShare& s : n.shares) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

/// Each agent's own correction: the time its capacity estimate gave its
/// share over the time the plan of that share takes.
std::string Correct(const FleetPlan& fp, std::map<std::string, double>* scale) {
  std::string why;
  for (const VehiclePlan& v : fp.survey.vehicles) {
    const VehicleShare* s = ShareOf(fp.negotiation, v.id);
    const double planned_s = v.flight_time_s + v.time_short_s;
    if (!s || !(s->capacity_m2 > 0) || !(planned_s > 0)) continue;
    const double packs_s = v.batteries * v.endurance_s;
    const double estimated_s = s->area_m2 / s->capacity_m2 * packs_s;
    const double ratio = estimated_s / planned_s;
    auto [it, fresh] = scale->emplace(v.id, 1.0);
    it->second *= ratio;
    if (v.photos_dropped > 0) {
      why += (why.empty() ? "" : "; ") + v.id + "'s plan takes " + Fixed(planned_s / 60, 1) +
             " min against the " + Fixed(packs_s / 60, 1) + " min of its " +
             std::to_string(v.batteries) + " pack(s), its capacity x " + Fixed(ratio, 3);
    }
  }
  return why;
}

/// What the packs lack, vehicle by vehicle.
void Shortfall(FleetPlan* fp) {
  const Grid& g = fp->survey.grid;
  fp->short_of_batteries = true;
  for (const VehiclePlan& v : fp->survey.vehicles) {
    if (v.photos_dropped == 0) continue;
    fp->area_short_m2 += v.photos_dropped * g.cell_w_m * g.cell_h_m;
    fp->time_short_s += v.time_short_s;
    fp->shortfall += (fp->shortfall.empty() ? "" : "; ") + v.id + " lacks " +
                     Fixed(v.time_short_s / 60, 1) + " min for " +
                     std::to_string(v.photos_dropped) + " of its " + std::to_string(v.cells) +
                     " cells with " + std::to_string(v.batteries) + " pack(s)";
  }
}

}  // namespace

FleetPlan PlanFleet(const mission::Mission& mission, const GridOptions& grid,
                    const CoverageOptions& coverage, NegotiationOptions negotiation,
                    const SurveyLimits& limits, int max_bargains) {
  CheckSurveyGrid(mission, grid);
  FleetPlan fp;
  for (fp.bargains = 1;; ++fp.bargains) {
    NegotiationResult n = Negotiate(mission, grid, negotiation);
    const bool partial_share =
        limits.allow_partial && n.status == NegotiationStatus::kInsufficientCapacity &&
        std::any_of(n.shares.begin(), n.shares.end(),
                    [](const VehicleShare& s) { return s.participated; });
    if (!n.ok() && !partial_share) {
      if (fp.bargains == 1) {
        fp.negotiation = std::move(n);
        return fp;
      }
      // The corrected capacities fall short of the field: the last plans
      // say by how much.
      --fp.bargains;
      fp.events.push_back("the corrected capacities fall short of the field: " + n.message);
      break;
    }
    fp.negotiation = std::move(n);
    fp.survey = PlanSurvey(mission, fp.negotiation, grid, coverage, limits);
    if (!AnyShort(fp.survey) || fp.bargains >= max_bargains) break;
    const std::string why = Correct(fp, &negotiation.capacity_scale);
    fp.events.push_back("bargain " + std::to_string(fp.bargains + 1) + ": " + why);
  }
  fp.capacity_scale = negotiation.capacity_scale;
  if (AnyShort(fp.survey)) Shortfall(&fp);
  return fp;
}

}  // namespace fleetmap::planning
