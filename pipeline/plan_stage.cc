#include "pipeline/plan_stage.h"

#include <iomanip>

#include "core/error.h"
#include "core/output_files.h"
#include "core/safe_name.h"
#include "core/text_format.h"
#include "pipeline/config/diagnostics.h"
#include "planning/survey/fleet_plan.h"
#include "planning/survey/plan_export.h"
#include "planning/survey/sorties.h"
#include "reports/rounding.h"
#include "reports/summary_json.h"
#include "pipeline/staged_dir.h"

namespace fleetmap::pipeline {
namespace {

/// An abort must come while its vehicle is still flying its plan.
void CheckAbortTimes(const Config& config, const planning::SurveyPlan& survey) {
  for (const auto& [id, at_s] : config.simulation.abort_at_s) {
    for (const planning::VehiclePlan& v : survey.vehicles) {
      if (v.id != id) continue;
      const double lands_s = v.flight.start_delay_s + planning::PlannedDurationS(v.flight);
      if (at_s < lands_s) continue;
      const auto line = config.abort_at_lines.find(id);
      throw ConfigError({{config.mission.source.string(),
                          line == config.abort_at_lines.end() ? 0 : line->second,
                          "simulation.abort_at_s." + id,
                          Fixed(at_s, 0) + " s is after " + id + " lands (planned at " +
                              Fixed(lands_s, 0) + " s after the fleet's start); an abort "
                              "must come during the flight"}});
    }
  }
}

}  // namespace

void WriteQgcPlans(const Config& config, const planning::VehiclePlan& v,
                   const std::filesystem::path& dir) {
  const mission::Mission& m = config.mission;
  const std::vector<mission::FlightPlan> sorties = planning::SortiesOf(v.flight);
  for (size_t k = 0; k < sorties.size(); ++k) {
    planning::VehiclePlan part = v;
    part.flight = sorties[k];
    const std::string name =
        sorties.size() == 1 ? v.id + ".plan" : v.id + "_sortie" + std::to_string(k + 1) + ".plan";
    WriteFileAtomic(OutputPath(dir, name),
                    planning::QgcPlan(part, v.flight.speed_mps,
                                      planning::FenceFor(part, m.field, m.frame,
                                                         config.grid.fence_margin_m)));
  }
}

namespace {

/// The negotiation and the plans, made to agree with the packs; one clear
/// error, naming the mission file, when there are none or they fall short.
planning::FleetPlan PlanOrExplain(const Config& config, std::ostream& log) {
  const mission::Mission& m = config.mission;
  const planning::SurveyLimits limits = SurveyLimitsOf(config);
  planning::FleetPlan fleet;
  try {
    fleet = planning::PlanFleet(m, config.grid, config.coverage, config.negotiation, limits);
  } catch (const Error& e) {
    // Name the mission file the user has to change.
    throw Error(e.source(), m.source.string() + ": " + e.message(), e.code());
  }
  const planning::NegotiationResult& neg = fleet.negotiation;
  for (const std::string& e : neg.events) log << "negotiation: " << e << "\n";
  for (const std::string& e : fleet.events) log << "negotiation: " << e << "\n";
  if (fleet.survey.vehicles.empty() && !neg.ok()) {
    throw Error(ErrorSource::kPlan, m.source.string() + ": " + neg.message,
                neg.status == planning::NegotiationStatus::kFailed ? ExitCode::kStageFailed : ExitCode::kBadInput);
  }
  if (fleet.short_of_batteries && !config.allow_partial) {
    throw Error(ErrorSource::kPlan,
                m.source.string() + ": the fleet cannot cover the field with the batteries it has: " +
                    Fixed(fleet.area_short_m2 / 1e4, 2) + " ha and " +
                    Fixed(fleet.time_short_s / 60, 1) + " min of flight short after " +
                    std::to_string(fleet.bargains) +
                    (fleet.bargains == 1 ? " negotiation (" : " negotiations (") + fleet.shortfall +
                    "); give vehicles more batteries (fleet[].batteries), add vehicles, or set "
                    "allow_partial: true to fly what the packs allow",
                ExitCode::kBadInput);
  }
  return fleet;
}

}  // namespace

planning::SurveyLimits SurveyLimitsOf(const Config& config) {
  planning::SurveyLimits limits;
  limits.reserve_fraction = config.negotiation.reserve_fraction;
  limits.battery_swap_s = config.simulation.battery_swap_s;
  limits.accel_mps2 = config.simulation.max_accel_mps2;
  limits.allow_partial = config.allow_partial;
  return limits;
}

PlanOutcome RunPlanStage(const Config& config, const std::filesystem::path& out,
                         std::ostream& log, bool write) {
  const mission::Mission& m = config.mission;
  planning::FleetPlan fleet = PlanOrExplain(config, log);
  planning::NegotiationResult& neg = fleet.negotiation;
  CheckAbortTimes(config, fleet.survey);
  log << "negotiation: " << neg.message << ", " << neg.messages
      << " messages, " << neg.bytes << " bytes, " << std::fixed
      << std::setprecision(3) << neg.time_s << " s\n";
  for (const planning::VehicleShare& s : neg.shares) {
    log << "  " << std::left << std::setw(10) << s.id << std::right
        << std::setprecision(2) << std::setw(8) << s.area_m2 / 1e4 << " ha  "
        << std::setprecision(1) << std::setw(5) << s.share * 100 << " %"
        << (s.note.empty() ? "" : "  (" + s.note + ")") << "\n";
  }
  log.unsetf(std::ios::fixed);

  planning::SurveyPlan& survey = fleet.survey;
  if (fleet.short_of_batteries) {
    survey.warnings.push_back("allow_partial: the packs leave " +
                              Fixed(fleet.area_short_m2 / 1e4, 2) + " ha unplanned (" +
                              fleet.shortfall + ")");
  }
  for (const std::string& w : survey.warnings) log << "warning: " << w << "\n";
  log << "coverage: grid " << survey.grid.rows << " x " << survey.grid.cols << " cells of "
      << std::fixed << std::setprecision(1) << survey.grid.cell_w_m << " x "
      << survey.grid.cell_h_m << " m, " << survey.target_cells << " target, "
      << survey.security_cells << " security; QoS " << survey.qos * 100 << " %, "
      << survey.total_turns << " turns, " << std::setprecision(4) << survey.planning_time_s
      << " s\n";
  for (const planning::VehiclePlan& v : survey.vehicles) {
    log << "  " << std::left << std::setw(10) << v.id << std::right << std::setw(5) << v.cells
        << " cells " << std::setw(4) << v.turns << " turns " << std::setw(3) << v.revisits
        << " revisits " << std::setprecision(0) << std::setw(6) << v.path_length_m << " m  "
        << std::setprecision(1) << v.flight_time_s / 60 << " min  " << v.planner << "\n";
  }
  log.unsetf(std::ios::fixed);

  if (!write) return {std::move(neg), std::move(survey), {}, {}};
  StagedDir plan(out, "plan", config.digest);
  WriteFileAtomic(plan.path() / "partition.geojson",
                  planning::PartitionGeoJson(neg, m.frame));
  WriteFileAtomic(plan.path() / "paths.geojson", planning::PathsGeoJson(survey, m.field.elevation_m, mission::Geoid()));
  WriteFileAtomic(plan.path() / "waypoints.csv", planning::WaypointsCsv(survey));
  WriteFileAtomic(plan.path() / "mission.kml", planning::MissionKml(neg, survey, m.frame));
  for (const planning::VehiclePlan& v : survey.vehicles) WriteQgcPlans(config, v, plan.path());
  nlohmann::json planning_json = reports::NegotiationSummary(neg);
  reports::AddSurveySummary(survey, &planning_json);
  planning_json["bargains"] = fleet.bargains;
  planning_json["bargain_events"] = fleet.events;
  if (fleet.short_of_batteries) {
    planning_json["unplanned_area_m2"] = reports::Round(fleet.area_short_m2, 1);
    planning_json["unplanned_time_s"] = reports::Round(fleet.time_short_s, 1);
  }
  plan.Commit();
  nlohmann::json timing = reports::PlanningTiming(neg, survey);
  return {std::move(neg), std::move(survey), std::move(planning_json), std::move(timing)};
}

}  // namespace fleetmap::pipeline
