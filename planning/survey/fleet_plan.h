#pragma once
#include <string>
#include <vector>

#include "mission/mission.h"
#include "planning/coverage/coverage.h"
#include "planning/coverage/grid_options.h"
#include "planning/negotiation/negotiation.h"
#include "planning/negotiation/negotiation_options.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::planning {

/// The partition and the coverage plans, made to agree.
struct FleetPlan {
  NegotiationResult negotiation;
  SurveyPlan survey;            ///< empty when the negotiation failed
  int bargains = 0;             ///< negotiations run (1: the first plans fitted)
  /// Vehicle id -> the factor its capacity estimate ended with.
  CapacityScale capacity_scale;
  std::vector<std::string> events;  ///< why each bargain after the first was run
  /// Some plan needs more than its vehicle's packs: what is short.
  bool short_of_batteries = false;
  double area_short_m2 = 0.0;
  double time_short_s = 0.0;
  std::string shortfall;        ///< names each vehicle and what it lacks
};

/// Negotiates the partition and plans every share; while a plan needs more
/// flight time than its vehicle's packs hold, every agent corrects its own
/// capacity estimate by the ratio of the time it estimated for its share to
/// the time its plan takes, and the fleet bargains again (at most
/// `max_bargains` times). A field beyond the estimated capacity (up to 4
/// times it) is bargained over with every capacity stretched alike and planned, so that the
/// plans say what is short. Returns after a failed negotiation with an
/// empty survey (the caller reports it).
/// Each agent's estimate starts from its `start` correction (none: 1) and
/// assumes the survey flown at limits.accel_mps2 with coverage.photo_hold_s
/// at each photo.
FleetPlan PlanFleet(const mission::Mission& mission, const GridOptions& grid,
                    const CoverageOptions& coverage, const NegotiationOptions& negotiation,
                    const SurveyLimits& limits, int max_bargains = 6,
                    const CapacityScale& start = {});

}  // namespace fleetmap::planning
