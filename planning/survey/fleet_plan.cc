#include "planning/survey/fleet_plan.h"

#include <algorithm>
#include <cmath>

#include "core/text_format.h"
#include "planning/survey/plan_timing.h"

namespace fleetmap::planning {
namespace {

/// Capacity corrections below this leave the shares as they are.
constexpr double kAgreedChange = 0.01;

/// A field beyond this many times the fleet's estimated capacity is not
/// planned.
constexpr double kMostStretch = 4.0;

/// The negotiation failed because the field is beyond the fleet, and
/// nobody has a share.
bool NoShares(const NegotiationResult& n) {
  return n.status == NegotiationStatus::kInsufficientCapacity &&
         std::none_of(n.shares.begin(), n.shares.end(),
                      [](const VehicleShare& s) { return s.participated; });
}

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
std::string Correct(const FleetPlan& fp, std::map<std::string, double>* scale,
                    double* largest_change, double* corrected_m2) {
  std::string why;
  *largest_change = 0.0;
  *corrected_m2 = 0.0;
  for (const VehiclePlan& v : fp.survey.vehicles) {
    const VehicleShare* s = ShareOf(fp.negotiation, v.id);
    const double planned_s = v.flight_time_s + v.time_short_s;
    if (!s || !(s->capacity_m2 > 0) || !(planned_s > 0)) continue;
    const double packs_s = v.batteries * v.endurance_s;
    const double estimated_s = s->area_m2 / s->capacity_m2 * packs_s;
    const double ratio = estimated_s / planned_s;
    auto [it, fresh] = scale->emplace(v.id, 1.0);
    it->second *= ratio;
    *largest_change = std::max(*largest_change, std::abs(ratio - 1.0));
    *corrected_m2 += s->capacity_m2 * ratio;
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
                    const CoverageOptions& coverage, const NegotiationOptions& negotiation,
                    const SurveyLimits& limits, int max_bargains, const CapacityScale& start) {
  CheckSurveyGrid(mission, grid);
  CapacityModel capacity{limits.accel_mps2, coverage.photo_hold_s + kPhotoSettleS, start};
  FleetPlan fp;
  bool stretched = false;
  for (fp.bargains = 1;; ++fp.bargains) {
    NegotiationResult n = Negotiate(mission, grid, negotiation, {}, capacity);
    if (!stretched && NoShares(n)) {
      // The field is beyond the fleet's estimate: bargain over it with every
      // capacity stretched alike, and let the
      // plans say what the packs allow. Not for a field many times the
      // fleet's reach: that stays the negotiation's error.
      stretched = true;
      double capacity_m2 = 0.0;
      for (const VehicleShare& s : n.shares) capacity_m2 += s.capacity_m2;
      if (capacity_m2 > 0 && n.field_area_m2 <= kMostStretch * capacity_m2) {
        const double stretch = 1.05 * n.field_area_m2 / capacity_m2;
        for (const mission::Vehicle& v : mission.fleet) {
          capacity.scale.emplace(v.id, 1.0).first->second *= stretch;
        }
        fp.events.push_back("the fleet can fly about " + Fixed(capacity_m2 / 1e4, 2) +
                            " ha of the field's " + Fixed(n.field_area_m2 / 1e4, 2) +
                            " ha; it is bargained over with every estimate stretched alike");
        n = Negotiate(mission, grid, negotiation, {}, capacity);
      }
    }
    // Shares beyond the estimates are planned: the plans say what is short.
    const bool partial_share =
        n.status == NegotiationStatus::kInsufficientCapacity &&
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
    double change = 0.0, corrected_m2 = 0.0;
    const std::string why = Correct(fp, &capacity.scale, &change, &corrected_m2);
    // The estimates already agree with the plans: bargaining again would
    // give the same shares.
    if (change < kAgreedChange) break;
    if (corrected_m2 < fp.negotiation.field_area_m2) {
      fp.events.push_back("the corrected capacities, " + Fixed(corrected_m2 / 1e4, 2) +
                          " ha, fall short of the field's " +
                          Fixed(fp.negotiation.field_area_m2 / 1e4, 2) + " ha: " + why);
      break;
    }
    fp.events.push_back("bargain " + std::to_string(fp.bargains + 1) + ": " + why);
  }
  fp.capacity_scale = capacity.scale;
  if (AnyShort(fp.survey)) Shortfall(&fp);
  return fp;
}

}  // namespace fleetmap::planning
