#include "pipeline/simulate_stage.h"

#include <chrono>
#include <cmath>
#include <iomanip>

#include "core/output_files.h"
#include "core/safe_name.h"
#include "planning/survey/detour.h"
#include "planning/survey/flown_coverage.h"
#include "reports/rounding.h"
#include "reports/flight_tables.h"
#include "pipeline/staged_dir.h"

namespace fleetmap::pipeline {
namespace {

/// Table A.1 for this build: the controllers of the ablation on the paper's
/// circle. It depends on nothing a mission sets, so it is flown once a
/// process (a test process simulates many missions).
const std::string& TableA1CsvOfThisBuild() {
  static const std::string csv = reports::TableA1Csv(
      control_sim::TableA1(mission::BuiltinPlatforms().at("hummingbird").physics));
  return csv;
}

}  // namespace

FlightOutcome RunSimulateStage(const Config& config, const PlanOutcome& plan,
                               const std::filesystem::path& out, std::ostream& log, bool write) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<mission::FlightPlan> plans;
  for (const planning::VehiclePlan& v : plan.survey.vehicles) plans.push_back(v.flight);
  FlightOutcome result;
  // Returns and resumptions keep the planned legs' clearance of the zones.
  result.fleet = control_sim::FlyFleet(
      config.mission, plans, config.simulation, config.negotiation.reserve_fraction,
      planning::DetourRoute(planning::ObstaclesOf(config.mission.field), config.grid.no_fly_margin_m),
      config.grid.min_separation_m);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const std::string& w : result.fleet.warnings) log << "warning: " << w << "\n";
  for (const std::string& e : result.fleet.errors) log << "error: " << e << "\n";
  std::vector<planning::TakenPhoto> photos;
  for (const control_sim::FlightLog& v : result.fleet.vehicles) {
    const mission::Camera& camera = config.mission.FindVehicle(v.vehicle)->camera;
    for (const control_sim::CaptureEvent& c : v.captures) {
      const mission::Footprint f = camera.FootprintAt(c.true_altitude_m);
      photos.push_back({c.true_utm, f.width_m, f.height_m});
    }
  }
  const planning::FlownCoverage flown = planning::MeasureFlownCoverage(plan.survey, photos);
  log << "simulation: " << config.simulation.controller << ", wind "
      << config.simulation.wind.speed_mps << " m/s, " << std::fixed << std::setprecision(2)
      << wall << " s\n";
  for (const control_sim::FlightLog& v : result.fleet.vehicles) {
    const control_sim::VehicleMetrics& m = v.metrics;
    log << "  " << std::left << std::setw(10) << v.vehicle << std::right << std::setprecision(2)
        << "PE " << m.position_error_pct << " % (" << m.position_error_rmse_m << " m)  HE "
        << m.altitude_error_pct << " %  TC " << std::setprecision(0) << m.coverage_time_s
        << " s  P " << m.path_length_m << " m  battery " << std::setprecision(1)
        << m.battery_used_pct << " %  photos " << m.photos << "/" << m.photos_planned
        << (m.returned_home ? "  RETURNED HOME" : "") << "\n";
  }
  if (std::isfinite(result.fleet.min_separation_m)) {
    log << "  closest approach " << std::setprecision(1) << result.fleet.min_separation_m << " m ("
        << result.fleet.min_separation_where << ")\n";
  } else {
    log << "  closest approach: none, no two vehicles were in the air together\n";
  }
  if (std::isfinite(result.fleet.no_fly_clearance_m)) {
    log << "  closest to a no-fly zone " << result.fleet.no_fly_clearance_m << " m ("
        << result.fleet.no_fly_clearance_where << ")\n";
  }
  log << "  QoS " << plan.survey.qos * 100 << " % planned, " << flown.qos * 100 << " % flown ("
      << flown.missed.size() << " target cells never photographed)\n";
  log.unsetf(std::ios::fixed);
  result.summary = reports::FlightSummary(result.fleet);
  result.summary["qos_planned"] = reports::Round(plan.survey.qos, 4);
  result.summary["qos_flown"] = reports::Round(flown.qos, 4);
  result.summary["target_cells"] = flown.target_cells;
  result.summary["photographed_cells"] = flown.photographed_cells;
  if (!write) return result;
  StagedDir flight(out, "flight", config.digest);
  for (const control_sim::FlightLog& v : result.fleet.vehicles) {
    WriteFileAtomic(OutputPath(flight.path(), v.vehicle + ".csv"),
                    reports::FlightCsv(v, config.mission.frame));
  }
  WriteFileAtomic(flight.path() / "metrics.csv", reports::MetricsCsv(result.fleet));
  WriteFileAtomic(flight.path() / "table_a1.csv", TableA1CsvOfThisBuild());
  WriteFileAtomic(flight.path() / "missed_cells.geojson",
                  planning::MissedCellsGeoJson(plan.survey.grid, flown.missed, config.mission.frame));
  flight.Commit();
  return result;
}

}  // namespace fleetmap::pipeline
