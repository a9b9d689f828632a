#pragma once
#include <vector>

#include "planning/coverage/grid.h"

namespace fleetmap::planning {

/// The lines of a grid a sweep follows: its rows (a line is a row, a
/// position a column) or its columns.
struct LineAxis {
  const Grid* grid;
  bool by_cols;

  int Line(int cell) const { return by_cols ? grid->Col(cell) : grid->Row(cell); }
  int Pos(int cell) const { return by_cols ? grid->Row(cell) : grid->Col(cell); }
  int Cell(int line, int pos) const {
    return by_cols ? grid->Index(pos, line) : grid->Index(line, pos);
  }
  /// Direction code (as StepDirection) of a step along a line.
  int Along(bool forward) const { return by_cols ? (forward ? 1 : 3) : (forward ? 0 : 2); }
  LineAxis Across() const { return {grid, !by_cols}; }
};

/// Consecutive cells (line, lo..hi) of one line.
struct Run {
  int line, lo, hi;
  int size() const { return hi - lo + 1; }
};

/// The runs of `cells` along each line, by line then position.
std::vector<Run> LineRuns(const LineAxis& axis, const std::vector<int>& cells);

/// Boustrophedon cellular decomposition: blocks of consecutive lines with one
/// run each, the runs of neighbouring lines overlapping one to one. Blocks
/// in order of their first line, then position.
std::vector<std::vector<Run>> BoustrophedonBlocks(const std::vector<Run>& runs);

/// A block swept as a snake, one line after the other, from one of its
/// corners: 0 first line from lo, 1 first line from hi, 2 last line from lo,
/// 3 last line from hi.
struct Snake {
  int first_cell, last_cell;
  int first_dir, last_dir;  ///< along the first and the last line
};
Snake SnakeEnds(const LineAxis& axis, const std::vector<Run>& block, int corner);
/// The snake's cells in order, through `append(cell, dir)`, `dir` the
/// direction code along the cell's line.
template <typename Append>
void SnakeCells(const LineAxis& axis, const std::vector<Run>& block, int corner, Append append) {
  const int n = static_cast<int>(block.size());
  bool forward = corner % 2 == 0;
  for (int k = 0; k < n; ++k) {
    const Run& r = block[corner >= 2 ? n - 1 - k : k];
    const int dir = axis.Along(forward);
    if (forward) {
      for (int q = r.lo; q <= r.hi; ++q) append(axis.Cell(r.line, q), dir);
    } else {
      for (int q = r.hi; q >= r.lo; --q) append(axis.Cell(r.line, q), dir);
    }
    forward = !forward;
  }
}

}  // namespace fleetmap::planning
