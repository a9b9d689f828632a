#include "pipeline/plan_stage.h"

#include <iomanip>

#include "mission/error.h"
#include "mission/output_files.h"
#include "planning/plan_export.h"
#include "reports/summary_json.h"

namespace fleetmap::pipeline {

planning::NegotiationResult RunPlanStage(const Config& config,
                                         const std::filesystem::path& out,
                                         std::ostream& log) {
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

  StagedDir plan(out, "plan");
  WriteFileAtomic(plan.path() / "partition.geojson",
                  planning::PartitionGeoJson(neg, m.frame));
  nlohmann::json summary = {{"mission", reports::MissionSummary(m)},
                            {"planning", reports::NegotiationSummary(neg)}};
  plan.Commit();
  WriteFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  return neg;
}

}  // namespace fleetmap::pipeline
