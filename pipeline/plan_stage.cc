#include "pipeline/plan_stage.h"

#include <iomanip>

#include "mission/error.h"
#include "mission/output_files.h"
#include "mission/safe_name.h"
#include "planning/plan_export.h"
#include "reports/summary_json.h"

namespace fleetmap::pipeline {

PlanOutcome RunPlanStage(const Config& config, const std::filesystem::path& out,
                         std::ostream& log, bool write) {
  const mission::Mission& m = config.mission;
  planning::NegotiationResult neg =
      planning::Negotiate(m, config.grid, config.negotiation);
  for (const std::string& e : neg.events) log << "negotiation: " << e << "\n";
  if (neg.status != planning::NegotiationStatus::kAgreement) {
    throw Error("planning", m.source.string() + ": " + neg.message,
                neg.status == planning::NegotiationStatus::kFailed ? 4 : 2);
  }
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

  planning::SurveyPlan survey;
  try {
    survey = planning::PlanSurvey(m, neg, config.grid, config.coverage,
                                  config.negotiation.reserve_fraction);
  } catch (const Error& e) {
    // Name the mission file the user has to change.
    throw Error(e.module(), m.source.string() + ": " + e.message(), e.exit_code());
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
  WriteFileAtomic(plan.path() / "paths.geojson", planning::PathsGeoJson(survey));
  WriteFileAtomic(plan.path() / "waypoints.csv", planning::WaypointsCsv(survey));
  WriteFileAtomic(plan.path() / "mission.kml", planning::MissionKml(neg, survey, m.frame));
  for (const planning::VehiclePlan& v : survey.vehicles) {
    WriteFileAtomic(OutputPath(plan.path(), v.id + ".plan"),
                    planning::QgcPlan(v, v.flight.speed_mps,
                                      planning::FenceFor(v, m.field, m.frame,
                                                         config.grid.fence_margin_m)));
  }
  nlohmann::json planning_json = reports::NegotiationSummary(neg);
  reports::AddSurveySummary(survey, &planning_json);
  plan.Commit();
  nlohmann::json timing = reports::PlanningTiming(neg, survey);
  return {std::move(neg), std::move(survey), std::move(planning_json), std::move(timing)};
}

}  // namespace fleetmap::pipeline
