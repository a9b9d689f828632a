#pragma once
#include <array>
#include <vector>

#include "planning/coverage/cell_decomposition.h"
#include "planning/coverage/coverage.h"

namespace fleetmap::planning {

/// A coverage problem's cells numbered 0..n-1 (in the problem's order), with
/// their 4-neighbours among the problem's cells.
struct CellGraph {
  const Grid* grid;
  std::vector<int> cells;                 ///< local -> grid index
  std::vector<std::array<int, 4>> nb;     ///< by direction code, -1 = none
  std::vector<int> degree;

  explicit CellGraph(const CoverageProblem& p);
  int size() const { return static_cast<int>(cells.size()); }
  /// The local number of grid cell (row, col), -1 when it is not one of
  /// the problem's.
  int Local(int row, int col) const {
    if (row < row0_ || row >= row0_ + rows_ || col < col0_ || col >= col0_ + cols_) return -1;
    return local_[static_cast<size_t>(row - row0_) * cols_ + (col - col0_)];
  }
  int Local(int grid_cell) const { return Local(grid->Row(grid_cell), grid->Col(grid_cell)); }
  bool Contains(int row, int col) const { return Local(row, col) >= 0; }
  /// Whether every cell between two of the problem's cells on one row (or
  /// one column) is the problem's too: O(1).
  bool RowOpen(int row, int col0, int col1) const {
    const int a = Local(row, col0), b = Local(row, col1);
    return a >= 0 && b >= 0 && row_run_[a] == row_run_[b];
  }
  bool ColOpen(int col, int row0, int row1) const {
    const int a = Local(row0, col), b = Local(row1, col);
    return a >= 0 && b >= 0 && col_run_[a] == col_run_[b];
  }
  bool Adjacent(int a, int b) const;  ///< local cells
  /// The cells' runs along rows (by_cols false) or columns, as LineRuns.
  const std::vector<Run>& Runs(bool by_cols) const { return by_cols ? col_runs_ : row_runs_; }

 private:
  /// The cells' bounding box: inside the grid, so at most grid.max_cells.
  int row0_ = 0, col0_ = 0, rows_ = 0, cols_ = 0;
  std::vector<int> local_;                        ///< over the box, -1 = none
  std::vector<int> row_run_, col_run_;  ///< each cell's run of consecutive cells
  std::vector<Run> row_runs_, col_runs_;
};

/// The boustrophedon sweep (MakeSweepPlanner) on a graph already built.
CellPath PlanSweep(const CoverageProblem& problem, const CoverageOptions& options,
                   const CellGraph& graph);

/// Direction code of the step between two neighbouring grid cells:
/// 0 +col, 1 +row, 2 -col, 3 -row.
inline int StepDirection(const Grid& g, int from, int to) {
  const int dr = g.Row(to) - g.Row(from), dc = g.Col(to) - g.Col(from);
  if (dc == 1) return 0;
  if (dr == 1) return 1;
  if (dc == -1) return 2;
  return 3;
}

/// Shortest paths (BFS) through the problem's cells.
class PathFinder {
 public:
  explicit PathFinder(const CellGraph& l) : l_(l), stamp_(l.size(), 0), parent_(l.size(), -1) {}
  /// From local cell `from` to the nearest cell with `target` set: the
  /// path excludes `from` and includes its end; empty when none is reachable.
  std::vector<int> Path(int from, const std::vector<char>& target);

 private:
  const CellGraph& l_;
  std::vector<int> stamp_, parent_;
  int round_ = 0;
};

/// The straight legs from grid cell `from` to `to`, along rows first (or
/// columns first), when every cell of them is one of the problem's (O(1));
/// `out` (may be null) gets their cells, without `from`, with `to`.
bool StraightLegs(const CellGraph& l, int from, int to, bool rows_first, std::vector<int>* out);

/// Appends grid cell `cell` to `path`, through the problem's cells when it
/// is not a neighbour of the path's last cell (those are revisits or
/// transit). `target` is scratch space of the graph's size, all zero.
void AppendCell(const CellGraph& l, PathFinder& finder, std::vector<char>& target, int cell,
                std::vector<int>* path);

}  // namespace fleetmap::planning
