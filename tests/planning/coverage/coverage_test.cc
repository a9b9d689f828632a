#include "planning/coverage/coverage.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

#include "planning/coverage/decomposition.h"
#include "planning/coverage/grid.h"

namespace fleetmap::planning {
namespace {

/// A rows x cols grid of 10 m cells with the given target cells.
Grid MakeGrid(int rows, int cols, const std::vector<int>& targets) {
  Grid g;
  g.rows = rows;
  g.cols = cols;
  g.cell_w_m = g.cell_h_m = 10.0;
  g.state.assign(rows * cols, CellState::kOutside);
  g.owner.assign(rows * cols, 0);
  for (int t : targets) g.state[t] = CellState::kTarget;
  return g;
}

/// A random connected blob of `n` cells grown from the centre of an 8 x 8
/// grid.
std::vector<int> RandomBlob(std::mt19937& rng, int n) {
  const int side = 8;
  std::vector<int> cells{side * side / 2 + side / 2};
  std::vector<char> in(side * side, 0);
  in[cells[0]] = 1;
  while (static_cast<int>(cells.size()) < n) {
    const int from = cells[rng() % cells.size()];
    const int r = from / side, c = from % side;
    const int d = rng() % 4;
    const int nr = r + (d == 1) - (d == 3), nc = c + (d == 0) - (d == 2);
    if (nr < 0 || nr >= side || nc < 0 || nc >= side) continue;
    const int idx = nr * side + nc;
    if (in[idx]) continue;
    in[idx] = 1;
    cells.push_back(idx);
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

/// Every revisit-free path from every start cell, for the fewest turns and
/// then the lowest wavefront potential at the end.
struct Best {
  int turns = std::numeric_limits<int>::max();
  int end = std::numeric_limits<int>::max();
};

void Exhaust(const Grid& g, const std::vector<int>& cells, const std::vector<int>& pot,
             std::vector<int>& path, std::vector<char>& used, Best* best) {
  if (path.size() == cells.size()) {
    const int turns = CountTurns(g, path);
    const int end = pot[std::lower_bound(cells.begin(), cells.end(), path.back()) - cells.begin()];
    if (turns < best->turns || (turns == best->turns && end < best->end)) *best = {turns, end};
    return;
  }
  int nb[4];
  const int n = g.Neighbours(path.back(), nb);
  for (int k = 0; k < n; ++k) {
    const auto it = std::lower_bound(cells.begin(), cells.end(), nb[k]);
    if (it == cells.end() || *it != nb[k]) continue;
    const size_t local = it - cells.begin();
    if (used[local]) continue;
    used[local] = 1;
    path.push_back(nb[k]);
    Exhaust(g, cells, pot, path, used, best);
    path.pop_back();
    used[local] = 0;
  }
}

TEST(Coverage, MinTurnSearchEqualsExhaustiveSearch) {
  std::mt19937 rng(7);
  int with_path = 0, trial = 0;
  // Random blobs often have no revisit-free path; draw until 100 have one
  // (issue 38: every start cell, 100 areas of up to 30 cells).
  for (; with_path < 100 && trial < 4000; ++trial) {
    const int n = 6 + static_cast<int>(rng() % 25);  // up to 30 cells
    const std::vector<int> cells = RandomBlob(rng, n);
    const Grid g = MakeGrid(8, 8, cells);
    CoverageProblem p{&g, cells, mission::Utm(-5, -5), mission::Utm(85, 85), 5.0};
    CoverageOptions o;
    o.planner = PlannerChoice::kWavefront;
    const CellPath got = MakeWavefrontPlanner()->Plan(p, o);
    ASSERT_TRUE(got.search_complete) << "trial " << trial << ": budget ran out";
    const std::vector<int> pot = WavefrontPotential(p);
    Best best;
    for (int s : cells) {
      std::vector<int> path{s};
      std::vector<char> used(cells.size(), 0);
      used[std::lower_bound(cells.begin(), cells.end(), s) - cells.begin()] = 1;
      Exhaust(g, cells, pot, path, used, &best);
    }
    SCOPED_TRACE("trial " + std::to_string(trial) + ", " + std::to_string(n) + " cells");
    if (best.turns == std::numeric_limits<int>::max()) {
      EXPECT_GT(got.revisits, 0);  // no revisit-free path exists
      continue;
    }
    ++with_path;
    EXPECT_EQ(got.revisits, 0);
    EXPECT_EQ(got.turns, best.turns);
    const int end = pot[std::lower_bound(cells.begin(), cells.end(), got.cells.back()) - cells.begin()];
    EXPECT_EQ(end, best.end);
  }
  EXPECT_GE(with_path, 100) << "after " << trial << " trials";
}

TEST(Coverage, RectangleIsCoveredByABoustrophedon) {
  std::vector<int> cells;
  for (int i = 0; i < 5 * 6; ++i) cells.push_back(i);
  const Grid g = MakeGrid(5, 6, cells);
  CoverageProblem p{&g, cells, mission::Utm(-5, -5), mission::Utm(-5, 60), 5.0};
  std::string why;
  const CellPath path = PlanCoverage(p, CoverageOptions{}, &why);
  EXPECT_EQ(path.revisits, 0);
  EXPECT_EQ(path.cells.size(), 30u);
  // 5 lines of 6 cells: two turns between lines.
  EXPECT_EQ(path.turns, 8) << why;
}

TEST(Coverage, PathsAreFourConnectedAndCoverEveryCell) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<int> cells = RandomBlob(rng, 20 + trial);
    const Grid g = MakeGrid(8, 8, cells);
    CoverageProblem p{&g, cells, mission::Utm(-5, -5), mission::Utm(85, 85), 5.0};
    for (const auto& planner :
         {MakeWavefrontPlanner(), MakeSweepPlanner(), MakeDecompositionPlanner()}) {
      const CellPath path = planner->Plan(p, CoverageOptions{});
      std::set<int> seen(path.cells.begin(), path.cells.end());
      EXPECT_EQ(seen.size(), cells.size()) << planner->name();
      for (size_t i = 1; i < path.cells.size(); ++i) {
        const int a = path.cells[i - 1], b = path.cells[i];
        EXPECT_EQ(std::abs(g.Row(a) - g.Row(b)) + std::abs(g.Col(a) - g.Col(b)), 1)
            << planner->name() << " jumps from " << g.CellName(a) << " to " << g.CellName(b);
      }
      EXPECT_EQ(path.revisits, static_cast<int>(path.cells.size() - cells.size()));
    }
  }
}

/// A 20 x 20 grid: four full rows on top of an arm three cells wide.
std::vector<int> WideTopOnANarrowArm() {
  std::vector<int> cells;
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 20; ++c) {
      if (r < 4 || c < 3) cells.push_back(r * 20 + c);
    }
  }
  return cells;
}

TEST(Coverage, DecompositionSweepsEachPieceItsOwnWay) {
  const std::vector<int> cells = WideTopOnANarrowArm();
  const Grid g = MakeGrid(20, 20, cells);
  CoverageProblem p{&g, cells, mission::Utm(-5, -5), mission::Utm(-5, -5), 5.0};
  const CellPath sweep = MakeSweepPlanner()->Plan(p, CoverageOptions{});
  const CellPath pieces = MakeDecompositionPlanner()->Plan(p, CoverageOptions{});
  // Rows or columns alone: 19 line changes of two turns each.
  EXPECT_EQ(sweep.turns, 38);
  // The top along its 4 rows (6 turns), the arm along its 3 columns (4),
  // and the way from one to the other.
  EXPECT_LE(pieces.turns, 13) << pieces.detail;
  EXPECT_EQ(pieces.revisits, 0) << pieces.detail;
  EXPECT_NE(pieces.detail.find("2 pieces, 1 along rows and 1 along columns"), std::string::npos)
      << pieces.detail;
  EXPECT_LT(pieces.time_s, sweep.time_s);
}

TEST(Coverage, AutoSearchesOnlySmallParts) {
  const std::vector<int> cells = WideTopOnANarrowArm();
  const Grid g = MakeGrid(20, 20, cells);
  CoverageProblem p{&g, cells, mission::Utm(-5, -5), mission::Utm(-5, -5), 5.0};
  std::string why;
  const CellPath big = PlanCoverage(p, CoverageOptions{}, &why);
  EXPECT_EQ(big.planner, "decomposition");
  EXPECT_EQ(big.nodes, 0);
  EXPECT_NE(why.find("not run: 128 cells"), std::string::npos) << why;
  std::vector<int> small;
  for (int i = 0; i < 5 * 6; ++i) small.push_back(i);
  const Grid h = MakeGrid(5, 6, small);
  CoverageProblem q{&h, small, mission::Utm(-5, -5), mission::Utm(-5, 60), 5.0};
  PlanCoverage(q, CoverageOptions{}, &why);
  EXPECT_NE(why.find("wavefront"), std::string::npos) << why;
}

TEST(Grid, BresenhamDrawsAConnectedLine) {
  const auto cells = BresenhamCells(mission::Utm(0.5, 0.5), mission::Utm(7.5, 3.5));
  EXPECT_EQ(cells.front(), std::make_pair(0, 0));
  EXPECT_EQ(cells.back(), std::make_pair(3, 7));
  EXPECT_EQ(cells.size(), 8u);  // one cell per column for a shallow line
}

TEST(Grid, FloodFillSeparatesParts) {
  // Two blobs in a 4 x 4 grid.
  const Grid g = MakeGrid(4, 4, {0, 1, 4, 10, 11, 15});
  const auto parts = FloodFill(g, [&](int i) { return g.state[i] == CellState::kTarget; });
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0], (std::vector<int>{0, 1, 4}));
  EXPECT_EQ(parts[1], (std::vector<int>{10, 11, 15}));
}

}  // namespace
}  // namespace fleetmap::planning
