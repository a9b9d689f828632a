// Coverage planning benchmark: time and turns against the number of cells,
// the min-turn wavefront search against the boustrophedon sweep, on
// non-convex sub-areas with holes; and the Belmonte plan on the paper's grid.
#include <chrono>
#include <cstdio>
#include <numbers>
#include <string>

#include "bench/bench_table.h"
#include "pipeline/config/config.h"
#include "planning/coverage/coverage.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/survey_plan.h"
#include "tests/support/generated_fields.h"

using namespace fleetmap;
using planning::CellState;

namespace {

/// An L-shaped sub-area of about `n` cells with two rectangular holes.
planning::Grid LShapeWithHoles(int n) {
  const int cols = static_cast<int>(std::sqrt(n * 1.6 / 0.79));
  const int rows = static_cast<int>(cols / 1.6);
  planning::Grid g;
  g.rows = rows;
  g.cols = cols;
  g.cell_w_m = g.cell_h_m = 10.0;
  g.state.assign(rows * cols, CellState::kTarget);
  g.owner.assign(rows * cols, 0);
  auto clear = [&](int r0, int r1, int c0, int c1) {
    for (int r = r0; r < r1; ++r)
      for (int c = c0; c < c1; ++c) g.state[g.Index(r, c)] = CellState::kOutside;
  };
  clear(rows / 2, rows, cols * 2 / 3, cols);                      // the L notch
  clear(rows / 5, rows / 5 + rows / 8, cols / 5, cols / 5 + cols / 10);  // hole 1
  clear(rows * 3 / 5, rows * 3 / 5 + rows / 10, cols / 2, cols / 2 + cols / 12);  // hole 2
  return g;
}

/// Every target cell of `g`, entered and left from beyond its corner.
planning::CoverageProblem WholeGrid(const planning::Grid& g) {
  planning::CoverageProblem p;
  p.grid = &g;
  for (int i = 0; i < static_cast<int>(g.state.size()); ++i) {
    if (g.state[i] == CellState::kTarget) p.cells.push_back(i);
  }
  p.entry = mission::Utm(-10, -10);
  p.exit = mission::Utm(-10, -10);
  return p;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}


/// Best of `n` runs of `plan`, s, after one run untimed (so that neither
/// planner pays for the allocator's first page faults: whichever ran
/// second was otherwise up to five times faster at 100 000 cells).
template <typename Plan>
double BestTime(int n, Plan plan) {
  plan();
  double best = 1e300;
  for (int i = 0; i < n; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    plan();
    best = std::min(best, Seconds(t0));
  }
  return best;
}

/// One row of the coverage table: fleetmap's planner (auto) against the
/// boustrophedon sweep, turns, revisits and time (best of several runs).
void CompareRow(const std::string& name, int cells, const std::string& planner, int turns,
                int revisits, double t, int sweep_turns, int sweep_revisits, double t_sweep) {
  std::printf("%-34s %7d %-13s %6d %8d %9.5f %6d %8d %9.5f %6.2f %6.1f\n", name.c_str(), cells,
              planner.c_str(), turns, revisits, t, sweep_turns, sweep_revisits, t_sweep,
              static_cast<double>(turns) / sweep_turns, t / t_sweep);
  bench::TableRow("coverage", name,
                  bench::Format("%d turns, %d revisits, %.5f s", turns, revisits, t),
                  bench::Format("boustrophedon: %d turns, %d revisits, %.5f s", sweep_turns,
                                sweep_revisits, t_sweep),
                  bench::Format("%.2f x the turns, %.1f x the time",
                                static_cast<double>(turns) / sweep_turns, t / t_sweep));
}

/// The objective named `name` (flight_time or turns).
planning::CoverageObjective ObjectiveNamed(const std::string& name) {
  return name == "turns" ? planning::CoverageObjective::kTurns
                         : planning::CoverageObjective::kFlightTime;
}

/// The fleet's lower bound: the longest vehicle's, s.
double FleetBoundS(const planning::SurveyPlan& s) {
  double bound_s = 0.0;
  for (const auto& v : s.vehicles) bound_s = std::max(bound_s, v.lower_bound_s);
  return bound_s;
}

/// Revisits over the fleet.
int FleetRevisits(const planning::SurveyPlan& s) {
  int revisits = 0;
  for (const auto& v : s.vehicles) revisits += v.revisits;
  return revisits;
}

/// A shipped mission planned with `auto` (under `objective`) and with the
/// sweep alone.
void CompareSurvey(const std::string& name, const std::string& file,
                   const std::string& objective) {
  auto c = pipeline::LoadConfig(file);
  c.coverage.objective = ObjectiveNamed(objective);
  const auto neg = planning::Negotiate(c.mission, c.grid, c.negotiation);
  auto sweep_options = c.coverage;
  sweep_options.planner = planning::PlannerChoice::kSweep;
  planning::SurveyPlan a, b;
  const double t = BestTime(3, [&] {
    a = planning::PlanSurvey(c.mission, neg, c.grid, c.coverage, c.negotiation.reserve_fraction);
  });
  // The boustrophedon on the very grid auto chose.
  auto same_grid = c.grid;
  same_grid.angle_deg = a.grid.angle_rad * 180.0 / std::numbers::pi;
  const double t_sweep = BestTime(3, [&] {
    b = planning::PlanSurvey(c.mission, neg, same_grid, sweep_options,
                             c.negotiation.reserve_fraction);
  });
  const int revisits = FleetRevisits(a), sweep_revisits = FleetRevisits(b);
  CompareRow(name + (objective == "turns" ? " (plan, turns)" : " (plan)"), a.target_cells, "auto", a.total_turns, revisits, t, b.total_turns,
             sweep_revisits, t_sweep);
  const double bound_s = FleetBoundS(a);
  std::printf("    fleet done %.1f s, lower bound %.1f s (%.3f x)\n", planning::FleetDoneS(a), bound_s,
              planning::FleetDoneS(a) / std::max(1e-9, bound_s));
  for (size_t i = 0; i < a.vehicles.size() && i < b.vehicles.size(); ++i) {
    std::printf("    %-6s %5d cells %4d turns (sweep %4d) %4d revisits (sweep %4d) "
                "flight %7.1f s (sweep %7.1f s; bound %7.1f s, %.3f x) in %d (%d) sorties, "
                "%.0f m (%.0f m)  %s\n",
                a.vehicles[i].id.c_str(), a.vehicles[i].cells, a.vehicles[i].turns,
                b.vehicles[i].turns, a.vehicles[i].revisits, b.vehicles[i].revisits,
                a.vehicles[i].flight_time_s, b.vehicles[i].flight_time_s, a.vehicles[i].lower_bound_s,
                a.vehicles[i].flight_time_s / std::max(1e-9, a.vehicles[i].lower_bound_s),
                a.vehicles[i].sorties,
                b.vehicles[i].sorties, a.vehicles[i].path_length_m, b.vehicles[i].path_length_m,
                a.vehicles[i].planner.c_str());
  }
}

double AngleDeg(const planning::SurveyPlan& s) { return s.grid.angle_rad * 180.0 / std::numbers::pi; }

/// `angle_deg: auto` with the 1-degree search against the field's own
/// angles alone (angle_step_deg 0, the planner before the search): done
/// time, bound, ratio, turns, angle and planning time of each; and the
/// fleet's done time planned at every 5 degrees.
void CompareAngleSearch(const std::string& name, const mission::Mission& m,
                        const planning::GridOptions& grid, const planning::CoverageOptions& coverage,
                        const planning::NegotiationOptions& negotiation, bool curve) {
  const auto neg = planning::Negotiate(m, grid, negotiation);
  planning::GridOptions field_only = grid;
  field_only.angle_step_deg = 0.0;
  planning::SurveyPlan searched, before;
  const double t = BestTime(3, [&] {
    searched = planning::PlanSurvey(m, neg, grid, coverage, negotiation.reserve_fraction);
  });
  const double t_before = BestTime(3, [&] {
    before = planning::PlanSurvey(m, neg, field_only, coverage, negotiation.reserve_fraction);
  });
  const double done = planning::FleetDoneS(searched), done_before = planning::FleetDoneS(before);
  std::printf("%-22s %7.1f %7.1f %5.3f %5d %4d %7.2f %7.4f | %7.1f %7.1f %5.3f %5d %4d %7.2f "
              "%7.4f  %5.3f\n",
              name.c_str(), done, FleetBoundS(searched), done / FleetBoundS(searched),
              searched.total_turns, FleetRevisits(searched), AngleDeg(searched), t, done_before,
              FleetBoundS(before), done_before / FleetBoundS(before), before.total_turns,
              FleetRevisits(before), AngleDeg(before), t_before, searched.qos);
  bench::TableRow("coverage", "angle search (1 degree, then 0.1): " + name,
                  bench::Format("done %.0f s, %.3f x its bound, at %.1f deg, planned in %.3f s",
                                done, done / FleetBoundS(searched), AngleDeg(searched), t),
                  bench::Format("field's angles alone: %.0f s, %.3f x, %.1f deg, %.3f s",
                                done_before, done_before / FleetBoundS(before), AngleDeg(before),
                                t_before),
                  bench::Format("%.3f x the done time, %.1f x the planning time",
                                done / done_before, t / t_before));
  if (!curve) return;
  std::printf("    done_s against the angle:");
  for (int a = 0; a < 90; a += 5) {
    planning::GridOptions fixed = grid;
    fixed.angle_deg = a;
    try {
      const auto p = planning::PlanSurvey(m, neg, fixed, coverage, negotiation.reserve_fraction);
      std::printf(" %d:%.0f", a, planning::FleetDoneS(p));
    } catch (const std::exception&) {
      std::printf(" %d:-", a);
    }
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string source = argc > 1 ? argv[1] : ".";
  std::printf("%-34s %7s %-13s %6s %8s %9s %6s %8s %9s %6s %6s\n", "case", "cells", "planner",
              "turns", "revisits", "time_s", "sweep", "sweep_rv", "sweep_s", "turns", "time");
  // Each case under the default objective (flight time), then under
  // `coverage.objective: turns`.
  for (const auto& [n, objective] : std::vector<std::pair<int, std::string>>{
           {1000, "flight_time"}, {1000, "turns"}, {10000, "flight_time"}, {10000, "turns"},
           {100000, "flight_time"}, {100000, "turns"}}) {
    const planning::Grid g = LShapeWithHoles(n);
    const planning::CoverageProblem p = WholeGrid(g);
    planning::CoverageOptions o;
    o.objective = ObjectiveNamed(objective);
    planning::CellPath best, sweep;
    std::string why;
    const int reps = n >= 100000 ? 5 : n >= 10000 ? 20 : 100;
    const double t_sweep = BestTime(reps, [&] { sweep = planning::MakeSweepPlanner()->Plan(p, o); });
    const double t = BestTime(reps, [&] { best = planning::PlanCoverage(p, o, &why); });
    CompareRow(bench::Format("L-shape, 2 holes, %zu cells%s", p.cells.size(),
                             objective == "turns" ? ", turns" : ""),
               static_cast<int>(p.cells.size()), best.planner, best.turns, best.revisits, t,
               sweep.turns, sweep.revisits, t_sweep);
    std::printf("    %s\n", why.c_str());
  }
  for (const std::string objective : {"flight_time", "turns"}) {
    CompareSurvey("Mendoza pivots", source + "/datasets/mendoza_pivots/mission.yaml", objective);
    CompareSurvey("La Mancha", source + "/datasets/lamancha_large/mission.yaml", objective);
  }
  std::printf("\ngrid angle search (angle_deg: auto), fleet done time against its lower bound:\n"
              "%-22s %7s %7s %5s %5s %4s %7s %7s | %7s %7s %5s %5s %4s %7s %7s  %5s\n", "case",
              "done_s", "bound_s", "ratio", "turns", "rv", "deg", "plan_s", "before", "bound",
              "ratio", "turns", "rv", "deg", "plan_s", "qos");
  for (const std::string ds : {"belmonte", "mendoza_pivots", "lamancha_large"}) {
    const auto c = pipeline::LoadConfig(source + "/datasets/" + ds + "/mission.yaml");
    CompareAngleSearch(ds, c.mission, c.grid, c.coverage, c.negotiation, true);
  }
  const char* kinds[] = {"convex", "non-convex", "holed"};
  for (int agents = 3; agents <= 7; ++agents) {
    for (int k = 0; k < 3; ++k) {
      int kind = 0;
      const auto m = testing_support::RandomMission(3 * agents + k, &kind, agents);
      CompareAngleSearch(bench::Format("%s, %d vehicles", kinds[kind], agents), m, {}, {}, {},
                         false);
    }
  }
  // Where the exact min-turn search finishes within its node budget: on
  // rectangles and L-shapes (what slabs of a field look like) of growing
  // size, the entry at a corner.
  std::printf("\nexact search within its node budget (%ld nodes):\n%-12s %6s %9s %10s %9s\n",
              planning::CoverageOptions{}.node_budget, "shape", "cells", "complete", "nodes",
              "time_s");
  for (int side : {4, 5, 6, 7, 8, 10, 12, 16, 20}) {
    for (int shape = 0; shape < 2; ++shape) {
      planning::Grid g;
      g.rows = side;
      g.cols = side + side / 2;
      g.cell_w_m = g.cell_h_m = 10.0;
      g.state.assign(g.rows * g.cols, CellState::kTarget);
      g.owner.assign(g.rows * g.cols, 0);
      if (shape == 1) {
        for (int r = g.rows / 2; r < g.rows; ++r)
          for (int c = g.cols / 2; c < g.cols; ++c) g.state[g.Index(r, c)] = CellState::kOutside;
      }
      const planning::CoverageProblem p = WholeGrid(g);
      const auto t0 = std::chrono::steady_clock::now();
      const planning::CellPath w = planning::MakeWavefrontPlanner()->Plan(p, planning::CoverageOptions{});
      std::printf("%-12s %6zu %9s %10ld %9.4f\n", shape ? "L-shape" : "rectangle", p.cells.size(),
                  w.search_complete ? "yes" : "no", w.nodes, Seconds(t0));
    }
  }
  const auto c = pipeline::LoadConfig(source + "/datasets/belmonte/paper_grid.yaml");
  const auto neg = planning::Negotiate(c.mission, c.grid, c.negotiation);
  double total = 1e9;
  planning::SurveyPlan s;
  for (int i = 0; i < 20; ++i) {  // best of 20
    s = planning::PlanSurvey(c.mission, neg, c.grid, c.coverage, c.negotiation.reserve_fraction);
    total = std::min(total, s.planning_time_s);
  }
  std::printf("\nBelmonte, 10 x 10 grid, strips: %d target cells, %d security, QoS %.1f %% "
              "(paper 72 %%), %d turns (paper 37: 9/8/20), planning %.5f s (paper 0.19 s)\n",
              s.target_cells, s.security_cells, 100 * s.qos, s.total_turns, total);
  bench::TableRow("coverage", "Belmonte, paper's 10 x 10 grid",
                  bench::Format("%d turns, QoS %.1f %%, %.5f s", s.total_turns, 100 * s.qos, total),
                  "paper Table VI: 37 turns, QoS 72 %, 0.19 s",
                  bench::Format("%.2f x the turns, %.0f x faster", s.total_turns / 37.0,
                                0.19 / total));
  for (const auto& v : s.vehicles) {
    std::printf("  %-5s %3d cells %3d turns %2d revisits  %s\n", v.id.c_str(), v.cells, v.turns,
                v.revisits, v.planner.c_str());
  }
  auto fewest = c;
  fewest.coverage.objective = planning::CoverageObjective::kTurns;
  const planning::SurveyPlan t = planning::PlanSurvey(fewest.mission, neg, fewest.grid,
                                                      fewest.coverage,
                                                      fewest.negotiation.reserve_fraction);
  std::printf("Belmonte, 10 x 10 grid, objective turns: QoS %.1f %%, %d turns, done in %.0f s "
              "(flight time: %.0f s)\n",
              100 * t.qos, t.total_turns, planning::FleetDoneS(t), planning::FleetDoneS(s));
  auto alt = c;
  alt.grid.separation = planning::GridOptions{}.separation == planning::Separation::kStrips
                            ? planning::Separation::kAltitude
                            : planning::Separation::kStrips;
  const auto neg2 = planning::Negotiate(alt.mission, alt.grid, alt.negotiation);
  const auto s2 = planning::PlanSurvey(alt.mission, neg2, alt.grid, alt.coverage,
                                       alt.negotiation.reserve_fraction);
  std::printf("Belmonte, separation altitude: QoS %.1f %%, %d turns, min separation %.1f m\n",
              100 * s2.qos, s2.total_turns, s2.min_separation_m);
  return 0;
}
