// Coverage planning benchmark: time and turns against the number of cells,
// the min-turn wavefront search against the boustrophedon sweep, on
// non-convex sub-areas with holes; and the Belmonte plan on the paper's grid.
#include <chrono>
#include <cstdio>
#include <string>

#include "bench/bench_table.h"
#include "pipeline/config.h"
#include "planning/coverage.h"
#include "planning/negotiation.h"
#include "planning/survey_plan.h"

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

}  // namespace

int main(int argc, char** argv) {
  const std::string source = argc > 1 ? argv[1] : ".";
  std::printf("%-28s %8s %9s %6s %9s %7s %9s %10s %6s\n", "case", "cells", "planner",
              "turns", "revisits", "sweep", "sweep_rev", "time_s", "ratio");
  for (int n : {1000, 10000, 100000}) {
    const planning::Grid g = LShapeWithHoles(n);
    const planning::CoverageProblem p = WholeGrid(g);
    planning::CoverageOptions o;
    const auto t0 = std::chrono::steady_clock::now();
    std::string why;
    const planning::CellPath best = planning::PlanCoverage(p, o, &why);
    const double t = Seconds(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const planning::CellPath sweep = planning::MakeSweepPlanner()->Plan(p, o);
    const double t_sweep = Seconds(t1);
    bench::TableRow("coverage", bench::Format("L-shape, 2 holes, %zu cells", p.cells.size()),
                    bench::Format("%d turns, %.4f s", best.turns, t),
                    bench::Format("boustrophedon: %d turns, %.4f s", sweep.turns, t_sweep),
                    bench::Format("%.2f x the turns, %.1f x the time",
                                  static_cast<double>(best.turns) / sweep.turns, t / t_sweep));
    std::printf("%-28s %8zu %9s %6d %9d %7d %9d %10.4f %6.2f\n", "L-shape with 2 holes",
                p.cells.size(), best.planner.c_str(), best.turns, best.revisits, sweep.turns,
                sweep.revisits, t, static_cast<double>(best.turns) / sweep.turns);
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
