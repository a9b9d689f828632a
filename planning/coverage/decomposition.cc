#include "planning/coverage/decomposition.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "planning/coverage/cell_decomposition.h"
#include "planning/coverage/cell_graph.h"
#include "planning/coverage/route_order.h"

namespace fleetmap::planning {
namespace {

/// A decomposed plan of some cells, without its route: the pieces' snakes
/// (time_s counts each turn TurnCostS).
struct DecompositionEstimate {
  int turns = 0;
  double time_s = 0.0;
};

/// Consecutive lines of one block, swept as a snake along `axis`'s lines.
struct Piece {
  LineAxis axis;
  std::vector<Run> runs;
};

/// The segment's runs turned across: one run per position, valid when each
/// position's lines are consecutive (checked by the caller).
std::vector<Run> Turned(const std::vector<Run>& block, int i, int j) {
  int lo = block[i].lo, hi = block[i].hi;
  for (int k = i; k < j; ++k) {
    lo = std::min(lo, block[k].lo);
    hi = std::max(hi, block[k].hi);
  }
  std::vector<Run> out;
  for (int pos = lo; pos <= hi; ++pos) {
    Run r{pos, -1, -1};
    for (int k = i; k < j; ++k) {
      if (block[k].lo > pos || block[k].hi < pos) continue;
      if (r.lo < 0) r.lo = block[k].line;
      r.hi = block[k].line;
    }
    out.push_back(r);
  }
  return out;
}

/// What a piece's snake costs: its turns and its flight time, s.
struct SnakeCost {
  double turn_s, speed_mps;
  double along_m, across_m;  ///< a cell's size along the block's lines and across
  /// A snake over `lines` lines of `cells` cells whose steps along a line
  /// are `step_m` long and from line to line `change_m`.
  double Time(int lines, int cells, double step_m, double change_m) const {
    return ((cells - lines) * step_m + (lines - 1) * change_m) / speed_mps +
           2.0 * (lines - 1) * turn_s;
  }
};

/// Splits a block into pieces for the shortest snakes: a segment of L lines
/// and N cells swept along its lines takes 2 (L - 1) turns, N - L steps along
/// and L - 1 across; across its C positions, 2 (C - 1) turns, which needs
/// each position's lines to be consecutive. A split costs two turns. Exact
/// over the split points (O(lines^2)). Returns the estimated turns and time.
DecompositionEstimate SplitBlock(const LineAxis& axis, const std::vector<Run>& block,
                                 const SnakeCost& cost, std::vector<Piece>* out) {
  const int n = static_cast<int>(block.size());
  constexpr double kNone = 1e300;
  std::vector<double> best(n + 1, kNone);
  std::vector<int> from(n + 1, -1), turns(n + 1, 0);
  std::vector<char> across(n + 1, 0);
  best[0] = 0;
  for (int i = 0; i < n; ++i) {
    const double split = i > 0 ? 2.0 * cost.turn_s + cost.across_m / cost.speed_mps : 0.0;
    int lo = block[i].lo, hi = block[i].hi, cells = 0;
    bool turnable = true;
    for (int j = i + 1; j <= n; ++j) {
      const Run& r = block[j - 1];
      cells += r.size();
      if (j > i + 1) {
        // A position left behind may not come back: the run may not reach
        // beyond its predecessor where the segment already extends further.
        const Run& q = block[j - 2];
        if ((r.lo < q.lo && lo < q.lo) || (r.hi > q.hi && hi > q.hi)) turnable = false;
        lo = std::min(lo, r.lo);
        hi = std::max(hi, r.hi);
      }
      const int lines = j - i, positions = hi - lo + 1;
      const double along = best[i] + split + cost.Time(lines, cells, cost.along_m, cost.across_m);
      if (along < best[j]) {
        best[j] = along;
        from[j] = i;
        across[j] = 0;
        turns[j] = turns[i] + (i > 0 ? 2 : 0) + 2 * (lines - 1);
      }
      const double turned =
          best[i] + split + cost.Time(positions, cells, cost.across_m, cost.along_m);
      if (turnable && turned < best[j]) {
        best[j] = turned;
        from[j] = i;
        across[j] = 1;
        turns[j] = turns[i] + (i > 0 ? 2 : 0) + 2 * (positions - 1);
      }
    }
  }
  std::vector<Piece> pieces;
  for (int j = n; j > 0; j = from[j]) {
    const int i = from[j];
    if (across[j]) {
      pieces.push_back({axis.Across(), Turned(block, i, j)});
    } else {
      pieces.push_back({axis, std::vector<Run>(block.begin() + i, block.begin() + j)});
    }
  }
  out->insert(out->end(), pieces.rbegin(), pieces.rend());
  return {turns[n], best[n]};
}

/// Turns of the straight legs from a cell left along `last_dir` to one left
/// along `first_dir`, the leg along the row (the column changes) first or
/// the one along the column.
int LegTurns(int last_dir, int dr, int dc, int first_dir, bool row_first) {
  int legs[2], n = 0;
  const int h = dc > 0 ? 0 : 2, v = dr > 0 ? 1 : 3;
  if (row_first && dc != 0) legs[n++] = h;
  if (dr != 0) legs[n++] = v;
  if (!row_first && dc != 0) legs[n++] = h;
  int turns = 0, prev = last_dir;
  for (int k = 0; k < n; ++k) {
    turns += prev >= 0 && legs[k] != prev;
    prev = legs[k];
  }
  return turns + (first_dir != prev);
}

/// A transit between grid cells `from` (left along `last_dir`, -1 for
/// none) and `to` (left along `first_dir`): the straight legs with fewer
/// turns that stay on the part's cells, else (`straight` false) the
/// shortest path through them, estimated as the legs and a detour.
struct Transit {
  int turns = 0;
  double length_m = 0.0;
  bool straight = false;
  bool row_first = true;
};
Transit PlanTransit(const CellGraph& l, int from, int last_dir, int to, int first_dir) {
  const Grid& g = *l.grid;
  const int dr = g.Row(to) - g.Row(from), dc = g.Col(to) - g.Col(from);
  Transit t;
  t.length_m = std::abs(dc) * g.cell_w_m + std::abs(dr) * g.cell_h_m;
  t.turns = 1 << 20;
  for (const bool row_first : {true, false}) {
    if (!row_first && (dr == 0 || dc == 0)) break;  // one leg: the same either way
    const int turns = LegTurns(last_dir, dr, dc, first_dir, row_first);
    if (turns < t.turns && StraightLegs(l, from, to, row_first, nullptr)) {
      t = {turns, t.length_m, true, row_first};
    }
  }
  if (!t.straight) {
    t.turns = std::min(LegTurns(last_dir, dr, dc, first_dir, true),
                       LegTurns(last_dir, dr, dc, first_dir, false)) + 2;
    t.length_m += 2 * std::min(g.cell_w_m, g.cell_h_m);
  }
  return t;
}

RouteCosts CostsOf(const CoverageProblem& p, const CoverageOptions& o, const CellGraph& l,
                   const std::vector<Piece>& pieces) {
  const Grid& g = *p.grid;
  const int n = static_cast<int>(pieces.size()), states = n * kPieceEntries;
  std::vector<Snake> ends;
  for (const Piece& piece : pieces) {
    for (int e = 0; e < kPieceEntries; ++e) ends.push_back(SnakeEnds(piece.axis, piece.runs, e));
  }
  RouteCosts c;
  c.pieces = n;
  c.start.resize(states);
  c.end.resize(states);
  c.transit.assign(static_cast<size_t>(states) * states, 0.0);
  for (int s = 0; s < states; ++s) {
    c.start[s] = (g.Center(ends[s].first_cell) - p.entry).norm() / p.speed_mps;
    c.end[s] = (g.Center(ends[s].last_cell) - p.exit).norm() / p.speed_mps;
    for (int t = 0; t < states; ++t) {
      if (s / kPieceEntries == t / kPieceEntries) continue;
      const Transit move = PlanTransit(l, ends[s].last_cell, ends[s].last_dir,
                                       ends[t].first_cell, ends[t].first_dir);
      c.transit[static_cast<size_t>(s) * states + t] =
          move.length_m / p.speed_mps + TurnCostS(o) * move.turns;
    }
  }
  return c;
}

/// The pieces of the cells whose `runs` are along rows (by_cols false) or
/// columns, and the estimate of their snakes alone.
std::vector<Piece> Decompose(const Grid& g, const std::vector<Run>& runs, bool by_cols,
                             const CoverageOptions& o, double speed_mps,
                             DecompositionEstimate* estimate) {
  const LineAxis axis{&g, by_cols};
  SnakeCost cost{TurnCostS(o), speed_mps, by_cols ? g.cell_h_m : g.cell_w_m,
                 by_cols ? g.cell_w_m : g.cell_h_m};
  std::vector<Piece> pieces;
  *estimate = {};
  for (const std::vector<Run>& block : BoustrophedonBlocks(runs)) {
    const DecompositionEstimate e = SplitBlock(axis, block, cost, &pieces);
    estimate->turns += e.turns;
    estimate->time_s += e.time_s;
  }
  return pieces;
}

/// The pieces along one axis, in their route's order.
struct Decomposition {
  std::vector<Piece> pieces;
  RouteCosts costs;
  RouteOrder route;
  /// Estimated time of the pieces' snakes; with the route's, a cost in
  /// seconds whose turns cost TurnCostS (so more under `objective: turns`).
  double snakes_s = 0.0;
  double time_s() const { return snakes_s + route.cost; }
};

/// Pieces beyond which the route problem is not built (its costs are
/// 16 pieces² numbers): the part is left to the boustrophedon.
constexpr int kMaxRoutePieces = 400;

/// The pieces along one axis in the heuristic's order (cheap, to compare
/// the axes; the one flown is then ordered exactly when it can be). No
/// route beyond kMaxRoutePieces.
Decomposition DecomposeAndOrder(const CoverageProblem& p, const CoverageOptions& o,
                                const CellGraph& l, bool by_cols) {
  Decomposition d;
  DecompositionEstimate estimate;
  d.pieces = Decompose(*p.grid, l.Runs(by_cols), by_cols, o, p.speed_mps, &estimate);
  d.snakes_s = estimate.time_s;
  if (static_cast<int>(d.pieces.size()) > kMaxRoutePieces) {
    d.route.cost = std::numeric_limits<double>::infinity();
    return d;
  }
  d.costs = CostsOf(p, o, l, d.pieces);
  d.route = HeuristicOrder(d.costs);
  return d;
}

/// The decomposition's cells in order, each piece's snake from its entry
/// corner, joined over straight legs or else the shortest paths.
CellPath FlyPieces(const CoverageProblem& p, const CoverageOptions& o, const CellGraph& l,
                   const Decomposition& d) {
  const std::vector<Piece>& pieces = d.pieces;
  const RouteOrder& route = d.route;
  CellPath path;
  path.planner = "decomposition";
  PathFinder finder(l);
  std::vector<char> target(l.size(), 0);
  std::vector<int> legs;
  // Each cell in turn: a neighbour directly, else over straight legs or
  // the shortest path.
  auto go_to = [&](int cell, int dir) {
    std::vector<int>& cells = path.cells;
    if (!cells.empty() && cells.back() != cell &&
        !l.Adjacent(l.Local(cells.back()), l.Local(cell))) {
      const int n = static_cast<int>(cells.size());
      const int last_dir = n >= 2 ? StepDirection(*p.grid, cells[n - 2], cells[n - 1]) : -1;
      const Transit move = PlanTransit(l, cells.back(), last_dir, cell, dir);
      if (move.straight) {
        StraightLegs(l, cells.back(), cell, move.row_first, &legs);
        cells.insert(cells.end(), legs.begin(), legs.end());
        return;
      }
    }
    AppendCell(l, finder, target, cell, &cells);
  };
  int along_cols = 0;
  for (size_t k = 0; k < route.pieces.size(); ++k) {
    const Piece& piece = pieces[route.pieces[k]];
    along_cols += piece.axis.by_cols;
    SnakeCells(piece.axis, piece.runs, route.entries[k], go_to);
  }
  const int n = static_cast<int>(pieces.size()), along_rows = n - along_cols;
  if (n == 1) {
    path.detail = std::string("one piece, along ") + (along_cols ? "columns" : "rows");
  } else {
    path.detail = std::to_string(n) + " pieces, " + std::to_string(along_rows) +
                  " along rows and " + std::to_string(along_cols) + " along columns, ordered by " +
                  route.method;
  }
  Score(p, o, &path);
  return path;
}

class DecompositionPlanner : public CoveragePlanner {
 public:
  std::string name() const override { return "decomposition"; }
  CellPath Plan(const CoverageProblem& p, const CoverageOptions& o) const override {
    const CellGraph l(p);
    // Both axes decomposed and ordered; the one estimated cheaper (faster,
    // or under `objective: turns` fewer turns) is flown.
    Decomposition rows = DecomposeAndOrder(p, o, l, false);
    Decomposition cols = DecomposeAndOrder(p, o, l, true);
    Decomposition& cheaper = cols.time_s() < rows.time_s() - 1e-9 ? cols : rows;
    CellPath sweep = PlanSweep(p, o, l);
    if (cheaper.route.pieces.empty()) {
      sweep.detail = "the plain boustrophedon: " + std::to_string(cheaper.pieces.size()) +
                     " pieces, more than the " + std::to_string(kMaxRoutePieces) +
                     " the route problem takes";
      return sweep;
    }
    if (cheaper.costs.pieces <= kExactRoutePieces) cheaper.route = ExactOrder(cheaper.costs);
    const CellPath best = FlyPieces(p, o, l, cheaper);
    // The plain boustrophedon, whose blocks are the decomposition's before
    // any split, when its order happens to be cheaper.
    if (PlanCostS(sweep, o) < PlanCostS(best, o) - 1e-9 ||
        (PlanCostS(sweep, o) <= PlanCostS(best, o) + 1e-9 && sweep.turns < best.turns)) {
      sweep.detail = std::string("the plain boustrophedon, ") +
                     (o.objective == CoverageObjective::kTurns ? "fewer turns (or as few, sooner) than"
                                             : "faster than") +
                     " the decomposition's " +
                     std::to_string(best.turns) + " turns and " + std::to_string(best.revisits) +
                     " revisits (" + best.detail + ")";
      return sweep;
    }
    return best;
  }
};

}  // namespace

std::unique_ptr<CoveragePlanner> MakeDecompositionPlanner() {
  return std::make_unique<DecompositionPlanner>();
}

}  // namespace fleetmap::planning
