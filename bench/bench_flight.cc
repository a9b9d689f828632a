// Flight simulation benchmark: the seed's Table A.1 (backstepping+FST
// against PID on a circle at 20 m in 10 m/s wind at 2, 5 and 10 m/s), the
// hover hold in a steady 10 m/s wind, and simulation speed (times real time)
// on the Belmonte mission.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "bench/bench_table.h"
#include "control_sim/controller.h"
#include "control_sim/flight.h"
#include "control_sim/table_a1.h"
#include "control_sim/trajectories.h"
#include "pipeline/config/config.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/survey_plan.h"

using namespace fleetmap;

namespace {
constexpr control_sim::TableA1Flight kTableA1{};
constexpr double kRadius = kTableA1.radius_m, kAltitude = kTableA1.altitude_m;
}  // namespace

int main(int argc, char** argv) {
  const std::string source = argc > 1 ? argv[1] : ".";
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const auto hb = mission::BuiltinPlatforms().at("hummingbird").physics;
  std::printf("Table A.1: circle r = %.0f m at %.0f m, wind %.0f m/s (Dryden), ideal sensors;\n"
              "PE = mean horizontal tracking error / altitude\n",
              kRadius, kAltitude, kTableA1.wind_mps);
  std::printf("%-18s %6s %8s %8s %10s %10s %8s %8s %10s\n", "controller", "att_hz", "v_ref",
              "v_mps", "PE_pct", "paper_pct", "rmse_m", "max_m", "HE_pct");
  // The ablation: pid, pid_ff, backstepping, backstepping_fst; the paper
  // has rows for the first and the last. Each with the attitude law at
  // every physics step and at the seed's 30 Hz.
  const std::vector<std::string>& names = control_sim::ControllerNames();
  const double paper[4][3] = {{2.5, 8, 23}, {NAN, NAN, NAN}, {NAN, NAN, NAN}, {1.2, 3.8, 6.7}};
  const std::vector<double>& rates = control_sim::TableA1AttitudeRatesHz();
  double pe[2][4][3] = {};
  for (size_t h = 0; h < rates.size() && h < 2; ++h) {
    for (size_t c = 0; c < names.size(); ++c) {
      int k = 0;
      for (double v : control_sim::TableA1SpeedsMps()) {
        control_sim::TableA1Row row;
        try {
          row = control_sim::FlyTableA1(hb, names[c], v, rates[h]);
        } catch (const std::exception& e) {
          std::printf("%-18s %6.0f %8.1f diverged: %s\n", names[c].c_str(), rates[h], v, e.what());
          ++k;
          continue;
        }
        const control_sim::TrackingResult& r = row.tracking;
        pe[h][c][k] = row.pe_pct;
        std::printf("%-18s %6.0f %8.1f %8.2f %10.2f %10.1f %8.3f %8.3f %10.2f\n", names[c].c_str(),
                    row.attitude_rate_hz, v, r.mean_speed_mps, row.pe_pct, paper[c][k++], r.rmse_m,
                    r.max_error_m, r.altitude_error_pct);
      }
    }
  }
  for (size_t h = 0; h < rates.size() && h < 2; ++h) {
    for (int k = 0; k < 3; ++k) {
      const double v[3] = {2, 5, 10};
      bench::TableRow("flight",
                      bench::Format("Table A.1 circle, %.0f m/s, 10 m/s wind, attitude law at %.0f Hz",
                                    v[k], rates[h]),
                      bench::Format("backstepping+FST PE %.2f %% (without FST %.2f %%)", pe[h][3][k],
                                    pe[h][2][k]),
                      bench::Format("PID %.2f %%, PID with feed-forward %.2f %% (paper: BS %.1f, "
                                    "PID %.1f %%)", pe[h][0][k], pe[h][1][k], paper[3][k], paper[0][k]),
                      bench::Format("%.2f x PID with feed-forward's error", pe[h][3][k] / pe[h][1][k]));
    }
  }
  control_sim::SimulationOptions o;  // Table A.1's conditions
  o.wind.speed_mps = kTableA1.wind_mps;
  o.wind.direction_deg = kTableA1.wind_from_deg;
  o.sensors.ideal = true;
  // The seed runs backstepping+FST at 30 Hz on the HL processor: the
  // attitude law's update rate, the torque held in between.
  std::printf("\nAttitude law's update rate (simulation.attitude_rate_hz), 10 m/s circle:\n");
  std::printf("%-18s %14s %10s %8s\n", "controller", "update_hz", "PE_pct", "max_m");
  for (const char* name : {"pid_ff", "backstepping_fst"}) {
    for (double rate : {0.0, 100.0, 30.0}) {
      control_sim::SimulationOptions a = o;
      a.controller = name;
      a.attitude_rate_hz = rate;
      const std::string hz = rate > 0 ? bench::Format("%.0f", rate) : "400 (physics)";
      const auto r = control_sim::FlyReference(
          hb, a, control_sim::CircleReference(kRadius, kAltitude, 10.0), 120.0, 20.0, 42);
      std::printf("%-18s %14s %10.2f %8.3f\n", name, hz.c_str(), 100 * r.mean_error_m / kAltitude,
                  r.max_error_m);
    }
  }
  // Hover in a steady wind.
  control_sim::SimulationOptions h = o;
  h.wind.turbulence = false;
  h.controller = "backstepping_fst";
  const auto hold = control_sim::HoldReference(Eigen::Vector3d(0, 0, kAltitude));
  for (double after : {5.0, 10.0, 20.0}) {
    const auto r = control_sim::FlyReference(hb, h, hold, after + 1.0, after, 1);
    std::printf("hover, steady 10 m/s wind, backstepping_fst: error %.4f m at %.0f-%.0f s\n",
                r.max_error_m, after, after + 1.0);
  }
  // Simulation speed on Belmonte.
  auto cfg = pipeline::LoadConfig(source + "/datasets/belmonte/mission.yaml");
  const auto neg = planning::Negotiate(cfg.mission, cfg.grid, cfg.negotiation);
  const auto plan = planning::PlanSurvey(cfg.mission, neg, cfg.grid, cfg.coverage,
                                         cfg.negotiation.reserve_fraction);
  std::vector<mission::FlightPlan> plans;
  for (const auto& v : plan.vehicles) plans.push_back(v.flight);
  const auto t0 = std::chrono::steady_clock::now();
  const auto fleet = control_sim::FlyFleet(cfg.mission, plans, cfg.simulation,
                                           cfg.negotiation.reserve_fraction);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double flown = 0;
  for (const auto& v : fleet.vehicles) flown += v.metrics.airborne_time_s;
  std::printf("\nBelmonte: %zu vehicles, %.0f s of flight simulated in %.3f s on one core "
              "(%.0f x real time per vehicle-second)\n",
              fleet.vehicles.size(), flown, wall, flown / wall);
  bench::TableRow("flight", "Belmonte mission, 3 vehicles, one core",
                  bench::Format("%.0f s of flight in %.3f s", flown, wall), "real time",
                  bench::Format("%.0f x real time", flown / wall));
  for (const auto& v : fleet.vehicles) {
    const auto& m = v.metrics;
    std::printf("  %-4s PE %.2f %% (%.2f m rmse) HE %.2f %% V %.2f m/s VW %.1f m/s TE %.0f s "
                "T̄E %.0f s TC %.0f s P %.0f m battery %.1f %% photos %d/%d\n",
                v.vehicle.c_str(), m.position_error_pct, m.position_error_rmse_m,
                m.altitude_error_pct, m.mean_speed_mps, m.wind_mean_mps, m.effective_time_s,
                m.hover_time_s, m.coverage_time_s, m.path_length_m, m.battery_used_pct, m.photos,
                m.photos_planned);
  }
  std::printf("  min separation %.1f m (%s)\n", fleet.min_separation_m,
              fleet.min_separation_where.c_str());
  return 0;
}
