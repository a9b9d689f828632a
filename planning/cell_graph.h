#pragma once
#include <array>
#include <unordered_map>
#include <vector>

#include "planning/coverage.h"

namespace fleetmap::planning {

/// A coverage problem's cells numbered 0..n-1 (in the problem's order), with
/// their 4-neighbours among the problem's cells.
struct CellGraph {
  const Grid* grid;
  std::vector<int> cells;                 ///< local -> grid index
  std::unordered_map<int, int> local_of;  ///< grid index -> local
  std::vector<std::array<int, 4>> nb;     ///< by direction code, -1 = none
  std::vector<int> degree;

  explicit CellGraph(const CoverageProblem& p);
  int size() const { return static_cast<int>(cells.size()); }
  /// Whether grid cell (row, col) is one of the problem's.
  bool Contains(int row, int col) const {
    return row >= row0_ && row < row0_ + rows_ && col >= col0_ && col < col0_ + cols_ &&
           member_[static_cast<size_t>(row - row0_) * cols_ + (col - col0_)];
  }
  bool Adjacent(int a, int b) const;  ///< local cells

 private:
  int row0_ = 0, col0_ = 0, rows_ = 0, cols_ = 0;  ///< the cells' bounding box
  std::vector<char> member_;                      ///< over the box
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
/// columns first), when every cell of them is one of the problem's: the
/// cells without `from`, with `to`; false when a leg leaves the problem.
bool StraightLegs(const CellGraph& l, int from, int to, bool rows_first, std::vector<int>* out);

/// Appends grid cell `cell` to `path`, through the problem's cells when it
/// is not a neighbour of the path's last cell (those are revisits or
/// transit). `target` is scratch space of the graph's size, all zero.
void AppendCell(const CellGraph& l, PathFinder& finder, std::vector<char>& target, int cell,
                std::vector<int>* path);

}  // namespace fleetmap::planning
