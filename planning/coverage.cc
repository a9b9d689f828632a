#include "planning/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <array>
#include <map>
#include <unordered_map>

namespace fleetmap::planning {
namespace {

using mission::Utm;

/// The problem's cells with local numbering and local adjacency.
struct Local {
  const Grid* grid;
  std::vector<int> cells;                 // local -> grid index
  std::unordered_map<int, int> local_of;  // grid index -> local
  std::vector<std::array<int, 4>> nb;     // local neighbours, -1 = none
  std::vector<int> degree;

  explicit Local(const CoverageProblem& p) : grid(p.grid), cells(p.cells) {
    local_of.reserve(cells.size() * 2);
    for (size_t i = 0; i < cells.size(); ++i) local_of[cells[i]] = static_cast<int>(i);
    nb.resize(cells.size());
    degree.assign(cells.size(), 0);
    for (size_t i = 0; i < cells.size(); ++i) {
      const int r = grid->Row(cells[i]), c = grid->Col(cells[i]);
      // Direction codes: 0 +col, 1 +row, 2 -col, 3 -row.
      const int dr[4] = {0, 1, 0, -1}, dc[4] = {1, 0, -1, 0};
      for (int d = 0; d < 4; ++d) {
        nb[i][d] = -1;
        if (!grid->Inside(r + dr[d], c + dc[d])) continue;
        auto it = local_of.find(grid->Index(r + dr[d], c + dc[d]));
        if (it != local_of.end()) {
          nb[i][d] = it->second;
          ++degree[i];
        }
      }
    }
  }
  int size() const { return static_cast<int>(cells.size()); }
};

int Direction(const Grid& g, int from, int to) {
  const int dr = g.Row(to) - g.Row(from), dc = g.Col(to) - g.Col(from);
  if (dc == 1) return 0;
  if (dr == 1) return 1;
  if (dc == -1) return 2;
  return 3;
}

int Nearest(const CoverageProblem& p, const mission::Utm& to) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.cells.size(); ++i) {
    const double d = (p.grid->Center(p.cells[i]) - to).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

/// BFS from local cell `from` to `to` through the problem's cells; the path
/// excludes `from` and includes `to`.
class PathFinder {
 public:
  explicit PathFinder(const Local& l) : l_(l), stamp_(l.size(), 0), parent_(l.size(), -1) {}
  std::vector<int> Path(int from, const std::vector<char>& target) {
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

 private:
  const Local& l_;
  std::vector<int> stamp_, parent_;
  int round_ = 0;
};

/// Branch-and-bound Hamiltonian path search with the fewest turns.
class MinTurnSearch {
 public:
  MinTurnSearch(const Local& l, const std::vector<int>& potential, long budget)
      : l_(l), pot_(potential), budget_(budget) {}

  /// Searches from `start`; returns false if the budget ran out.
  bool Run(int start) {
    const int n = l_.size();
    visited_.assign(n, 0);
    deg_ = l_.degree;
    zeros_ = ones_ = 0;
    for (int i = 0; i < n; ++i) Count(i, +1);
    path_.clear();
    frames_.clear();
    Visit(start);
    path_.push_back(start);
    frames_.push_back(MakeFrame(start, -1, 0));
    while (!frames_.empty()) {
      Frame& f = frames_.back();
      if (static_cast<int>(path_.size()) == n) {
        Record(f.turns);
        Pop();
        continue;
      }
      if (f.k == f.count) {
        Pop();
        continue;
      }
      const int next = f.cand[f.k++];
      if (++nodes_ > budget_) {
        while (!frames_.empty()) Pop();
        return false;
      }
      const int d = Direction(*l_.grid, l_.cells[f.cell], l_.cells[next]);
      const int turns = f.turns + (f.dir >= 0 && d != f.dir ? 1 : 0);
      if (turns > best_turns_ || (turns == best_turns_ && best_end_ == 0)) continue;
      Visit(next);
      path_.push_back(next);
      if (Dead(next)) {
        path_.pop_back();
        Unvisit(next);
        continue;
      }
      frames_.push_back(MakeFrame(next, d, turns));
    }
    return true;
  }

  bool found() const { return !best_path_.empty(); }
  const std::vector<int>& best_path() const { return best_path_; }
  long nodes() const { return nodes_; }

 private:
  struct Frame {
    int cell, dir, turns;
    int cand[4];
    int count = 0, k = 0;
  };

  void Count(int i, int sign) {
    if (visited_[i]) return;
    if (deg_[i] == 0) zeros_ += sign;
    if (deg_[i] == 1) ones_ += sign;
  }
  void Visit(int x) {
    Count(x, -1);
    visited_[x] = 1;
    for (int w : l_.nb[x]) {
      if (w < 0) continue;
      Count(w, -1);
      --deg_[w];
      Count(w, +1);
    }
  }
  void Unvisit(int x) {
    for (int w : l_.nb[x]) {
      if (w < 0) continue;
      Count(w, -1);
      ++deg_[w];
      Count(w, +1);
    }
    visited_[x] = 0;
    Count(x, +1);
  }
  void Pop() {
    Unvisit(frames_.back().cell);
    path_.pop_back();
    frames_.pop_back();
  }
  /// Unvisited cells that can no longer be reached, or more dead ends than
  /// one path can finish in.
  bool Dead(int head) const {
    const int remaining = l_.size() - static_cast<int>(path_.size());
    if (remaining == 0) return false;
    int adj0 = 0, adj1 = 0;
    for (int w : l_.nb[head]) {
      if (w < 0 || visited_[w]) continue;
      if (deg_[w] == 0) ++adj0;
      if (deg_[w] == 1) ++adj1;
    }
    if (adj0 > 0 && remaining > 1) return true;
    if (zeros_ - adj0 > 0) return true;
    if (ones_ - adj1 > 1) return true;
    return false;
  }
  Frame MakeFrame(int cell, int dir, int turns) const {
    Frame f{cell, dir, turns, {0, 0, 0, 0}, 0, 0};
    for (int d = 0; d < 4; ++d) {
      const int w = l_.nb[cell][d];
      if (w >= 0 && !visited_[w]) f.cand[f.count++] = w;
    }
    // Straight on first (fewer turns), then up the gradient (seed §3.3).
    auto before = [&](int a, int b) {
      const bool sa = dir >= 0 && Direction(*l_.grid, l_.cells[cell], l_.cells[a]) == dir;
      const bool sb = dir >= 0 && Direction(*l_.grid, l_.cells[cell], l_.cells[b]) == dir;
      if (sa != sb) return sa;
      if (pot_[a] != pot_[b]) return pot_[a] > pot_[b];
      return a < b;
    };
    // Insertion sort of at most four candidates.
    for (int i = 1; i < f.count; ++i) {
      for (int j = i; j > 0 && before(f.cand[j], f.cand[j - 1]); --j) {
        std::swap(f.cand[j], f.cand[j - 1]);
      }
    }
    return f;
  }
  void Record(int turns) {
    const int end = pot_[path_.back()];
    if (turns < best_turns_ || (turns == best_turns_ && end < best_end_)) {
      best_turns_ = turns;
      best_end_ = end;
      best_path_ = path_;
    }
  }

  const Local& l_;
  const std::vector<int>& pot_;
  long budget_;
  long nodes_ = 0;
  std::vector<char> visited_;
  std::vector<int> deg_;
  int zeros_ = 0, ones_ = 0;
  std::vector<int> path_;
  std::vector<Frame> frames_;
  int best_turns_ = std::numeric_limits<int>::max();
  int best_end_ = std::numeric_limits<int>::max();
  std::vector<int> best_path_;
};

/// Gradient walk that crosses visited cells to the nearest unvisited one
/// when it is stuck: complete coverage with revisits.
std::vector<int> WalkWithRevisits(const Local& l, const std::vector<int>& pot,
                                  int start) {
  const int n = l.size();
  std::vector<char> unvisited(n, 1);
  std::vector<int> path{start};
  unvisited[start] = 0;
  int left = n - 1, cur = start, dir = -1;
  PathFinder finder(l);
  while (left > 0) {
    int best = -1;
    for (int d = 0; d < 4; ++d) {
      const int w = l.nb[cur][d];
      if (w < 0 || !unvisited[w]) continue;
      const bool straight = d == dir;
      if (best < 0) {
        best = w;
        continue;
      }
      const bool best_straight = Direction(*l.grid, l.cells[cur], l.cells[best]) == dir;
      if ((straight && !best_straight) || (straight == best_straight && pot[w] > pot[best])) best = w;
    }
    if (best >= 0) {
      dir = Direction(*l.grid, l.cells[cur], l.cells[best]);
      path.push_back(best);
      unvisited[best] = 0;
      --left;
      cur = best;
      continue;
    }
    const std::vector<int> hop = finder.Path(cur, unvisited);
    if (hop.empty()) break;  // cannot happen for a connected problem
    for (int c : hop) {
      path.push_back(c);
      if (unvisited[c]) {
        unvisited[c] = 0;
        --left;
      }
    }
    dir = hop.size() >= 1 ? Direction(*l.grid, l.cells[path[path.size() - 2]], l.cells[hop.back()]) : -1;
    cur = hop.back();
  }
  return path;
}

class WavefrontPlanner : public CoveragePlanner {
 public:
  std::string name() const override { return "wavefront"; }
  CellPath Plan(const CoverageProblem& p, const CoverageOptions& o) const override {
    const Local l(p);
    const std::vector<int> pot = WavefrontPotential(p);
    CellPath out;
    out.planner = name();
    bool complete = true;
    std::vector<int> best;
    int best_turns = std::numeric_limits<int>::max(), best_end = 0;
    const std::vector<int> starts = StartCells(p, kStartCandidates);
    const long budget = o.node_budget / static_cast<long>(starts.size());
    for (int s : starts) {
      MinTurnSearch search(l, pot, budget);
      complete = search.Run(l.local_of.at(s)) && complete;
      out.nodes += search.nodes();
      if (!search.found()) continue;
      const std::vector<int>& path = search.best_path();
      std::vector<int> grid_path;
      for (int c : path) grid_path.push_back(l.cells[c]);
      const int turns = CountTurns(*p.grid, grid_path);
      const int end = pot[path.back()];
      if (turns < best_turns || (turns == best_turns && end < best_end)) {
        best_turns = turns;
        best_end = end;
        best = grid_path;
      }
    }
    if (best.empty()) {
      const int start = l.local_of.at(starts.front());
      for (int c : WalkWithRevisits(l, pot, start)) best.push_back(l.cells[c]);
    }
    out.cells = best;
    out.search_complete = complete;
    Score(p, o, &out);
    return out;
  }
};

/// Boustrophedon cellular decomposition of the problem along rows (or
/// columns): blocks of consecutive lines with one run each, runs overlapping
/// one to one from line to line; each block is swept as a snake.
class SweepPlanner : public CoveragePlanner {
 public:
  std::string name() const override { return "sweep"; }
  CellPath Plan(const CoverageProblem& p, const CoverageOptions& o) const override {
    const Local l(p);
    CellPath best;
    bool have = false;
    for (int by_cols = 0; by_cols < 2; ++by_cols) {
      CellPath path = Sweep(p, l, by_cols != 0);
      Score(p, o, &path);
      if (!have || path.time_s < best.time_s - 1e-9) {
        best = std::move(path);
        have = true;
      }
    }
    return best;
  }

 private:
  struct Run {
    int line, lo, hi;  // cells (line, lo..hi) along the line
  };
  struct Block {
    std::vector<Run> runs;  // consecutive lines
  };

  static CellPath Sweep(const CoverageProblem& p, const Local& l, bool by_cols) {
    const Grid& g = *p.grid;
    auto line_of = [&](int c) { return by_cols ? g.Col(c) : g.Row(c); };
    auto pos_of = [&](int c) { return by_cols ? g.Row(c) : g.Col(c); };
    auto cell_at = [&](int line, int pos) {
      return by_cols ? g.Index(pos, line) : g.Index(line, pos);
    };
    // Runs per line.
    std::map<int, std::vector<int>> by_line;
    for (int c : l.cells) by_line[line_of(c)].push_back(pos_of(c));
    std::map<int, std::vector<Run>> runs;
    for (auto& [line, v] : by_line) {
      std::sort(v.begin(), v.end());
      for (size_t i = 0; i < v.size();) {
        size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
        runs[line].push_back({line, v[i], v[j]});
        i = j + 1;
      }
    }
    // Blocks: extend while the runs of consecutive lines overlap one to one.
    std::vector<Block> blocks;
    std::map<std::pair<int, int>, int> block_of;  // (line, lo) -> block
    auto overlaps = [](const Run& a, const Run& b) { return a.lo <= b.hi && b.lo <= a.hi; };
    for (auto& [line, rs] : runs) {
      auto prev = runs.find(line - 1);
      for (const Run& r : rs) {
        int extend = -1;
        if (prev != runs.end()) {
          int count = 0;
          const Run* only = nullptr;
          for (const Run& q : prev->second) {
            if (overlaps(q, r)) {
              ++count;
              only = &q;
            }
          }
          if (count == 1) {
            int back = 0;
            for (const Run& q : rs) back += overlaps(*only, q);
            if (back == 1) extend = block_of.at({only->line, only->lo});
          }
        }
        if (extend < 0) {
          extend = static_cast<int>(blocks.size());
          blocks.emplace_back();
        }
        blocks[extend].runs.push_back(r);
        block_of[{r.line, r.lo}] = extend;
      }
    }
    // Visit blocks nearest first, each from its nearest corner.
    CellPath path;
    path.planner = "sweep";
    PathFinder finder(l);
    std::vector<char> target(l.size(), 0);
    std::vector<char> done(blocks.size(), 0);
    Utm here = p.entry;
    auto go_to = [&](int cell) {
      if (path.cells.empty()) {
        path.cells.push_back(cell);
        return;
      }
      const int from = l.local_of.at(path.cells.back());
      const int to = l.local_of.at(cell);
      if (from == to) return;
      bool adjacent = false;
      for (int w : l.nb[from]) adjacent = adjacent || w == to;
      if (adjacent) {
        path.cells.push_back(cell);
        return;
      }
      target[to] = 1;
      for (int c : finder.Path(from, target)) path.cells.push_back(l.cells[c]);
      target[to] = 0;
    };
    for (size_t k = 0; k < blocks.size(); ++k) {
      int pick = -1, corner = 0;
      double best = std::numeric_limits<double>::infinity();
      for (size_t b = 0; b < blocks.size(); ++b) {
        if (done[b]) continue;
        const auto& rs = blocks[b].runs;
        const int corners[4] = {cell_at(rs.front().line, rs.front().lo),
                                cell_at(rs.front().line, rs.front().hi),
                                cell_at(rs.back().line, rs.back().lo),
                                cell_at(rs.back().line, rs.back().hi)};
        for (int q = 0; q < 4; ++q) {
          const double d = (g.Center(corners[q]) - here).squaredNorm();
          if (d < best) {
            best = d;
            pick = static_cast<int>(b);
            corner = q;
          }
        }
      }
      done[pick] = 1;
      std::vector<Run> rs = blocks[pick].runs;
      if (corner >= 2) std::reverse(rs.begin(), rs.end());
      bool forward = corner % 2 == 0;
      for (const Run& r : rs) {
        if (forward) {
          for (int q = r.lo; q <= r.hi; ++q) go_to(cell_at(r.line, q));
        } else {
          for (int q = r.hi; q >= r.lo; --q) go_to(cell_at(r.line, q));
        }
        forward = !forward;
      }
      here = g.Center(path.cells.back());
    }
    return path;
  }
};

}  // namespace

bool CoverageOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (planner != "auto" && planner != "wavefront" && planner != "sweep") {
    return fail("planner must be auto, wavefront or sweep");
  }
  if (node_budget < 1) return fail("node_budget must be >= 1");
  if (!(turn_time_s >= 0)) return fail("turn_time_s must be >= 0");
  if (!(photo_hold_s >= 0)) return fail("photo_hold_s must be >= 0");
  return true;
}

std::vector<int> StartCells(const CoverageProblem& p, int k) {
  std::vector<std::pair<double, int>> d;
  for (int c : p.cells) d.push_back({(p.grid->Center(c) - p.entry).squaredNorm(), c});
  std::sort(d.begin(), d.end());
  std::vector<int> out;
  for (int i = 0; i < k && i < static_cast<int>(d.size()); ++i) out.push_back(d[i].second);
  return out;
}

std::vector<int> WavefrontPotential(const CoverageProblem& p) {
  const Local l(p);
  std::vector<int> pot(l.size(), -1);
  const int goal = Nearest(p, p.exit);
  std::vector<int> queue{goal};
  pot[goal] = 0;
  for (size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    for (int w : l.nb[c]) {
      if (w >= 0 && pot[w] < 0) {
        pot[w] = pot[c] + 1;
        queue.push_back(w);
      }
    }
  }
  return pot;
}

int CountTurns(const Grid& grid, const std::vector<int>& cells) {
  int turns = 0, dir = -1;
  for (size_t i = 1; i < cells.size(); ++i) {
    const int d = Direction(grid, cells[i - 1], cells[i]);
    if (dir >= 0 && d != dir) ++turns;
    dir = d;
  }
  return turns;
}

void Score(const CoverageProblem& p, const CoverageOptions& o, CellPath* path) {
  const Grid& g = *p.grid;
  path->turns = CountTurns(g, path->cells);
  path->revisits = static_cast<int>(path->cells.size()) - static_cast<int>(p.cells.size());
  path->length_m = 0.0;
  for (size_t i = 1; i < path->cells.size(); ++i) {
    path->length_m += (g.Center(path->cells[i]) - g.Center(path->cells[i - 1])).norm();
  }
  path->time_s = path->length_m / p.speed_mps + path->turns * o.turn_time_s +
                 static_cast<double>(p.cells.size()) * o.photo_hold_s;
}

std::unique_ptr<CoveragePlanner> MakeWavefrontPlanner() {
  return std::make_unique<WavefrontPlanner>();
}
std::unique_ptr<CoveragePlanner> MakeSweepPlanner() {
  return std::make_unique<SweepPlanner>();
}

CellPath PlanCoverage(const CoverageProblem& problem,
                      const CoverageOptions& options, std::string* why) {
  std::vector<std::unique_ptr<CoveragePlanner>> planners;
  if (options.planner != "sweep") planners.push_back(MakeWavefrontPlanner());
  if (options.planner != "wavefront") planners.push_back(MakeSweepPlanner());
  std::vector<CellPath> paths;
  for (const auto& planner : planners) paths.push_back(planner->Plan(problem, options));
  size_t best = 0;
  for (size_t i = 1; i < paths.size(); ++i) {
    if (paths[i].time_s < paths[best].time_s - 1e-9) best = i;
  }
  // The winner reports whether the min-turn search, if it ran, finished.
  for (const CellPath& c : paths) {
    if (c.planner == "wavefront") {
      paths[best].search_complete = c.search_complete;
      paths[best].nodes = c.nodes;
    }
  }
  if (why) {
    std::ostringstream s;
    s.precision(0);
    s << std::fixed;
    auto describe = [&](const CellPath& c) {
      s << c.planner << " (" << c.turns << " turns, " << c.revisits
        << " revisits, " << c.time_s << " s)";
    };
    describe(paths[best]);
    for (size_t i = 0; i < paths.size(); ++i) {
      if (i == best) continue;
      s << (paths.size() > 1 ? " beat " : "");
      describe(paths[i]);
    }
    if (paths.size() == 1) s << " (the only planner asked for)";
    *why = s.str();
  }
  return paths[best];
}

}  // namespace fleetmap::planning
