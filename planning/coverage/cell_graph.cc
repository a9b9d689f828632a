#include "planning/coverage/cell_graph.h"

#include <algorithm>

namespace fleetmap::planning {

CellGraph::CellGraph(const CoverageProblem& p) : grid(p.grid), cells(p.cells) {
  if (!cells.empty()) {
    int r1 = grid->Row(cells[0]), c1 = grid->Col(cells[0]);
    row0_ = r1;
    col0_ = c1;
    for (int c : cells) {
      row0_ = std::min(row0_, grid->Row(c));
      col0_ = std::min(col0_, grid->Col(c));
      r1 = std::max(r1, grid->Row(c));
      c1 = std::max(c1, grid->Col(c));
    }
    rows_ = r1 - row0_ + 1;
    cols_ = c1 - col0_ + 1;
    local_.assign(static_cast<size_t>(rows_) * cols_, -1);
    for (size_t i = 0; i < cells.size(); ++i) {
      const int c = cells[i];
      local_[static_cast<size_t>(grid->Row(c) - row0_) * cols_ + (grid->Col(c) - col0_)] =
          static_cast<int>(i);
    }
  }
  row_run_.assign(cells.size(), -1);
  col_run_.assign(cells.size(), -1);
  // Each cell's run ids: a cell's run along its row is that of its -col
  // neighbour, along its column that of its -row neighbour.
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const int i = local_[static_cast<size_t>(r) * cols_ + c];
      if (i < 0) continue;
      const int left = c > 0 ? local_[static_cast<size_t>(r) * cols_ + c - 1] : -1;
      const int up = r > 0 ? local_[static_cast<size_t>(r - 1) * cols_ + c] : -1;
      row_run_[i] = left >= 0 ? row_run_[left] : i;
      col_run_[i] = up >= 0 ? col_run_[up] : i;
    }
  }
  row_runs_ = LineRuns({grid, false}, cells);
  col_runs_ = LineRuns({grid, true}, cells);
  nb.resize(cells.size());
  degree.assign(cells.size(), 0);
  const int dr[4] = {0, 1, 0, -1}, dc[4] = {1, 0, -1, 0};
  for (size_t i = 0; i < cells.size(); ++i) {
    const int r = grid->Row(cells[i]), c = grid->Col(cells[i]);
    for (int d = 0; d < 4; ++d) {
      nb[i][d] = -1;
      const int w = Local(r + dr[d], c + dc[d]);
      if (w >= 0) {
        nb[i][d] = w;
        ++degree[i];
      }
    }
  }
}

bool CellGraph::Adjacent(int a, int b) const {
  return std::find(nb[a].begin(), nb[a].end(), b) != nb[a].end();
}

std::vector<int> PathFinder::Path(int from, const std::vector<char>& target) {
  ++round_;
  std::vector<int> queue{from};
  stamp_[from] = round_;
  for (size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    if (c != from && target[c]) {
      std::vector<int> path;
      for (int x = c; x != from; x = parent_[x]) path.push_back(x);
      std::reverse(path.begin(), path.end());
      return path;
    }
    for (int w : l_.nb[c]) {
      if (w < 0 || stamp_[w] == round_) continue;
      stamp_[w] = round_;
      parent_[w] = c;
      queue.push_back(w);
    }
  }
  return {};
}

bool StraightLegs(const CellGraph& l, int from, int to, bool rows_first, std::vector<int>* out) {
  const Grid& g = *l.grid;
  const int r0 = g.Row(from), c0 = g.Col(from), r1 = g.Row(to), c1 = g.Col(to);
  // The corner: the row leg first ends at (r0, c1), the column leg at (r1, c0).
  const bool open = rows_first ? l.RowOpen(r0, c0, c1) && l.ColOpen(c1, r0, r1)
                               : l.ColOpen(c0, r0, r1) && l.RowOpen(r1, c0, c1);
  if (!open || !out) return open;
  out->clear();
  int r = r0, c = c0;
  for (int leg = 0; leg < 2; ++leg) {
    const bool along_row = (leg == 0) == rows_first;  // moving along a row: the column changes
    while (along_row ? c != c1 : r != r1) {
      if (along_row) {
        c += c1 > c ? 1 : -1;
      } else {
        r += r1 > r ? 1 : -1;
      }
      out->push_back(g.Index(r, c));
    }
  }
  return true;
}

void AppendCell(const CellGraph& l, PathFinder& finder, std::vector<char>& target, int cell,
                std::vector<int>* path) {
  if (path->empty()) {
    path->push_back(cell);
    return;
  }
  const int from = l.Local(path->back());
  const int to = l.Local(cell);
  if (from == to) return;
  if (l.Adjacent(from, to)) {
    path->push_back(cell);
    return;
  }
  target[to] = 1;
  for (int c : finder.Path(from, target)) path->push_back(l.cells[c]);
  target[to] = 0;
}

}  // namespace fleetmap::planning
