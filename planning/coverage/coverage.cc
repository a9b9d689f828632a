#include "planning/coverage/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "planning/coverage/cell_decomposition.h"
#include "planning/coverage/cell_graph.h"
#include "planning/coverage/decomposition.h"

namespace fleetmap::planning {
namespace {

using mission::Utm;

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

/// Branch-and-bound Hamiltonian path search with the fewest turns (then
/// the lowest potential at its end), bounded by the best an earlier start
/// found: a path is kept only when it beats (`best_turns`, `best_end`).
class MinTurnSearch {
 public:
  MinTurnSearch(const CellGraph& l, const std::vector<int>& potential, long budget,
                int best_turns, int best_end)
      : l_(l), pot_(potential), budget_(budget), best_turns_(best_turns), best_end_(best_end) {}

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
      const int d = StepDirection(*l_.grid, l_.cells[f.cell], l_.cells[next]);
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
  int best_turns() const { return best_turns_; }
  int best_end() const { return best_end_; }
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
      const bool sa = dir >= 0 && StepDirection(*l_.grid, l_.cells[cell], l_.cells[a]) == dir;
      const bool sb = dir >= 0 && StepDirection(*l_.grid, l_.cells[cell], l_.cells[b]) == dir;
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

  const CellGraph& l_;
  const std::vector<int>& pot_;
  long budget_;
  long nodes_ = 0;
  std::vector<char> visited_;
  std::vector<int> deg_;
  int zeros_ = 0, ones_ = 0;
  std::vector<int> path_;
  std::vector<Frame> frames_;
  int best_turns_, best_end_;
  std::vector<int> best_path_;
};

/// Gradient walk that crosses visited cells to the nearest unvisited one
/// when it is stuck: complete coverage with revisits.
std::vector<int> WalkWithRevisits(const CellGraph& l, const std::vector<int>& pot,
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
      const bool best_straight = StepDirection(*l.grid, l.cells[cur], l.cells[best]) == dir;
      if ((straight && !best_straight) || (straight == best_straight && pot[w] > pot[best])) best = w;
    }
    if (best >= 0) {
      dir = StepDirection(*l.grid, l.cells[cur], l.cells[best]);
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
    dir = hop.size() >= 1 ? StepDirection(*l.grid, l.cells[path[path.size() - 2]], l.cells[hop.back()]) : -1;
    cur = hop.back();
  }
  return path;
}

class WavefrontPlanner : public CoveragePlanner {
 public:
  std::string name() const override { return "wavefront"; }
  CellPath Plan(const CoverageProblem& p, const CoverageOptions& o) const override {
    const CellGraph l(p);
    const std::vector<int> pot = WavefrontPotential(p);
    CellPath out;
    out.planner = name();
    bool complete = true;
    std::vector<int> best;
    int best_turns = std::numeric_limits<int>::max(), best_end = std::numeric_limits<int>::max();
    // Every start cell, nearest the entry first, each bounded by the best
    // so far: exact over all of them (the 3 nearest alone missed plans with
    // up to 5 fewer turns on 23 of 60 small parts).
    const std::vector<int> starts = StartCells(p, static_cast<int>(p.cells.size()));
    for (int s : starts) {
      MinTurnSearch search(l, pot, o.node_budget - out.nodes, best_turns, best_end);
      complete = search.Run(l.Local(s)) && complete;
      out.nodes += search.nodes();
      if (search.found()) {
        best_turns = search.best_turns();
        best_end = search.best_end();
        best.clear();
        for (int c : search.best_path()) best.push_back(l.cells[c]);
      }
      if (!complete) break;
    }
    if (best.empty()) {
      const int start = l.Local(starts.front());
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
    return PlanSweep(p, o, CellGraph(p));
  }

  static CellPath PlanSweep(const CoverageProblem& p, const CoverageOptions& o,
                            const CellGraph& l) {
    CellPath best;
    bool have = false;
    for (int by_cols = 0; by_cols < 2; ++by_cols) {
      CellPath path = Sweep(p, l, by_cols != 0);
      Score(p, o, &path);
      if (!have || PlanCostS(path, o) < PlanCostS(best, o) - 1e-9) {
        best = std::move(path);
        have = true;
      }
    }
    return best;
  }

 private:
  static CellPath Sweep(const CoverageProblem& p, const CellGraph& l, bool by_cols) {
    const Grid& g = *p.grid;
    const LineAxis axis{&g, by_cols};
    const std::vector<std::vector<Run>> blocks = BoustrophedonBlocks(l.Runs(by_cols));
    // Visit blocks nearest first, each from its nearest corner.
    CellPath path;
    path.planner = "sweep";
    PathFinder finder(l);
    std::vector<char> target(l.size(), 0);
    std::vector<char> done(blocks.size(), 0);
    Utm here = p.entry;
    for (size_t k = 0; k < blocks.size(); ++k) {
      int pick = -1, corner = 0;
      double best = std::numeric_limits<double>::infinity();
      for (size_t b = 0; b < blocks.size(); ++b) {
        if (done[b]) continue;
        for (int q = 0; q < 4; ++q) {
          const double d = (g.Center(SnakeEnds(axis, blocks[b], q).first_cell) - here).squaredNorm();
          if (d < best) {
            best = d;
            pick = static_cast<int>(b);
            corner = q;
          }
        }
      }
      done[pick] = 1;
      SnakeCells(axis, blocks[pick], corner,
                 [&](int cell, int) { AppendCell(l, finder, target, cell, &path.cells); });
      here = g.Center(path.cells.back());
    }
    return path;
  }
};

}  // namespace

const OptionSchema<CoverageOptions>& CoverageOptions::Schema() {
  using O = CoverageOptions;
  static const OptionSchema<O> schema = OptionSchema<O>()
        .Choice("planner", &O::planner, PlannerChoiceNames(),
                 "which planners run ([coverage planning](planning.md#coverage-planning-grid-paths-"
                 "flight-plans)): auto the decomposition, and the wavefront's exact search on parts "
                 "of at most 40 cells, keeping the faster plan; or only the one named")
        .Choice("objective", &O::objective, CoverageObjectiveNames(),
                "what the planners minimise: the flight time (a turn costing `turn_time_s`), or "
                "the turns first and then the time")
        .Integer("node_budget", &O::node_budget, {1, 1e9}, "min-turn search nodes per part")
        .Number("turn_time_s", &O::turn_time_s, Range::NonNegative(),
                "time a turn costs (stop, yaw, accelerate), s")
        .Number("photo_hold_s", &O::photo_hold_s, Range::NonNegative(),
                "hover at each photo waypoint, s");
  return schema;
}

bool CoverageOptions::IsValid(std::string* why) const { return Schema().Check(*this, why); }

std::vector<int> StartCells(const CoverageProblem& p, int k) {
  std::vector<std::pair<double, int>> d;
  for (int c : p.cells) d.push_back({(p.grid->Center(c) - p.entry).squaredNorm(), c});
  std::sort(d.begin(), d.end());
  std::vector<int> out;
  for (int i = 0; i < k && i < static_cast<int>(d.size()); ++i) out.push_back(d[i].second);
  return out;
}

std::vector<int> WavefrontPotential(const CoverageProblem& p) {
  const CellGraph l(p);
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
    const int d = StepDirection(grid, cells[i - 1], cells[i]);
    // A reversal is two quarter turns, as a U-turn between lines is.
    if (dir >= 0 && d != dir) turns += d == (dir + 2) % 4 ? 2 : 1;
    dir = d;
  }
  return turns;
}

double TurnCostS(const CoverageOptions& o) {
  return o.turn_time_s + (o.objective == CoverageObjective::kTurns ? kTurnWeightS : 0.0);
}

double PlanCostS(const CellPath& path, const CoverageOptions& o) {
  return path.time_s + (o.objective == CoverageObjective::kTurns ? kTurnWeightS * path.turns : 0.0);
}

void Score(const CoverageProblem& p, const CoverageOptions& o, CellPath* path) {
  const Grid& g = *p.grid;
  path->turns = CountTurns(g, path->cells);
  path->revisits = static_cast<int>(path->cells.size()) - static_cast<int>(p.cells.size());
  path->length_m = 0.0;
  for (size_t i = 1; i < path->cells.size(); ++i) {
    const int a = path->cells[i - 1], b = path->cells[i];
    const int dr = std::abs(g.Row(b) - g.Row(a)), dc = std::abs(g.Col(b) - g.Col(a));
    // A step to a neighbour is a cell's width or height (no trigonometry).
    path->length_m += dr + dc == 1 ? (dc == 1 ? g.cell_w_m : g.cell_h_m)
                                   : (g.Center(b) - g.Center(a)).norm();
  }
  path->time_s = path->length_m / p.speed_mps + path->turns * o.turn_time_s +
                 static_cast<double>(p.cells.size()) * o.photo_hold_s;
}

std::unique_ptr<CoveragePlanner> MakeWavefrontPlanner() {
  return std::make_unique<WavefrontPlanner>();
}
CellPath PlanSweep(const CoverageProblem& problem, const CoverageOptions& options,
                   const CellGraph& graph) {
  return SweepPlanner::PlanSweep(problem, options, graph);
}

std::unique_ptr<CoveragePlanner> MakeSweepPlanner() {
  return std::make_unique<SweepPlanner>();
}

CellPath PlanCoverage(const CoverageProblem& problem,
                      const CoverageOptions& options, std::string* why) {
  const PlannerChoice asked = options.planner;
  const int cells = static_cast<int>(problem.cells.size());
  const bool search = asked == PlannerChoice::kWavefront ||
                      (asked == PlannerChoice::kAuto && cells <= kExactSearchCells);
  std::vector<std::unique_ptr<CoveragePlanner>> planners;
  if (asked == PlannerChoice::kAuto || asked == PlannerChoice::kDecomposition) {
    planners.push_back(MakeDecompositionPlanner());
  }
  if (search) planners.push_back(MakeWavefrontPlanner());
  if (asked == PlannerChoice::kSweep) planners.push_back(MakeSweepPlanner());
  std::vector<CellPath> paths;
  for (const auto& planner : planners) paths.push_back(planner->Plan(problem, options));
  size_t best = 0;
  for (size_t i = 1; i < paths.size(); ++i) {
    if (PlanCostS(paths[i], options) < PlanCostS(paths[best], options) - 1e-9) best = i;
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
        << " revisits, " << c.time_s << " s";
      if (!c.detail.empty()) s << "; " << c.detail;
      s << ")";
    };
    describe(paths[best]);
    for (size_t i = 0; i < paths.size(); ++i) {
      if (i == best) continue;
      s << " beat ";
      describe(paths[i]);
    }
    if (asked != PlannerChoice::kAuto) {
      s << " (the only planner asked for)";
    } else if (!search) {
      s << "; the wavefront's exact search not run: " << cells << " cells, above the "
        << kExactSearchCells << " it finishes within";
    }
    if (options.objective == CoverageObjective::kTurns) s << "; objective: the fewest turns";
    *why = s.str();
  }
  return paths[best];
}

}  // namespace fleetmap::planning
