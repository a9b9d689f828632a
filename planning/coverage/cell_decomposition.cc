#include "planning/coverage/cell_decomposition.h"

#include <algorithm>

namespace fleetmap::planning {

std::vector<Run> LineRuns(const LineAxis& axis, const std::vector<int>& cells) {
  if (cells.empty()) return {};
  // Counting sort by position, then stably by line: O(cells + extent).
  int line0 = axis.Line(cells[0]), line1 = line0, pos0 = axis.Pos(cells[0]), pos1 = pos0;
  for (int c : cells) {
    line0 = std::min(line0, axis.Line(c));
    line1 = std::max(line1, axis.Line(c));
    pos0 = std::min(pos0, axis.Pos(c));
    pos1 = std::max(pos1, axis.Pos(c));
  }
  auto counting_sort = [](const std::vector<int>& in, int lo, int hi, auto key) {
    std::vector<int> start(hi - lo + 2, 0), out(in.size());
    for (int c : in) ++start[key(c) - lo + 1];
    for (size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    for (int c : in) out[start[key(c) - lo]++] = c;
    return out;
  };
  const std::vector<int> by_pos =
      counting_sort(cells, pos0, pos1, [&](int c) { return axis.Pos(c); });
  const std::vector<int> sorted =
      counting_sort(by_pos, line0, line1, [&](int c) { return axis.Line(c); });
  std::vector<Run> runs;
  for (size_t i = 0; i < sorted.size();) {
    const int line = axis.Line(sorted[i]);
    size_t j = i;
    while (j + 1 < sorted.size() && axis.Line(sorted[j + 1]) == line &&
           axis.Pos(sorted[j + 1]) == axis.Pos(sorted[j]) + 1) {
      ++j;
    }
    runs.push_back({line, axis.Pos(sorted[i]), axis.Pos(sorted[j])});
    i = j + 1;
  }
  return runs;
}

std::vector<std::vector<Run>> BoustrophedonBlocks(const std::vector<Run>& runs) {
  std::vector<std::vector<Run>> blocks;
  std::vector<int> block_of(runs.size(), -1);
  auto overlaps = [](const Run& a, const Run& b) { return a.lo <= b.hi && b.lo <= a.hi; };
  size_t prev_begin = 0, prev_end = 0;  // the previous line's runs
  for (size_t begin = 0; begin < runs.size();) {
    size_t end = begin;
    while (end < runs.size() && runs[end].line == runs[begin].line) ++end;
    const bool consecutive = prev_end > prev_begin && runs[prev_begin].line == runs[begin].line - 1;
    for (size_t i = begin; i < end; ++i) {
      int extend = -1;
      if (consecutive) {
        int count = 0;
        size_t only = 0;
        for (size_t q = prev_begin; q < prev_end; ++q) {
          if (overlaps(runs[q], runs[i])) {
            ++count;
            only = q;
          }
        }
        if (count == 1) {
          int back = 0;
          for (size_t q = begin; q < end; ++q) back += overlaps(runs[only], runs[q]);
          if (back == 1) extend = block_of[only];
        }
      }
      if (extend < 0) {
        extend = static_cast<int>(blocks.size());
        blocks.emplace_back();
      }
      blocks[extend].push_back(runs[i]);
      block_of[i] = extend;
    }
    prev_begin = begin;
    prev_end = end;
    begin = end;
  }
  return blocks;
}

Snake SnakeEnds(const LineAxis& axis, const std::vector<Run>& block, int corner) {
  const int n = static_cast<int>(block.size());
  const bool first_forward = corner % 2 == 0;
  const bool last_forward = (n % 2 == 1) == first_forward;
  const Run& first = corner >= 2 ? block.back() : block.front();
  const Run& last = corner >= 2 ? block.front() : block.back();
  return {axis.Cell(first.line, first_forward ? first.lo : first.hi),
          axis.Cell(last.line, last_forward ? last.hi : last.lo), axis.Along(first_forward),
          axis.Along(last_forward)};
}

}  // namespace fleetmap::planning
