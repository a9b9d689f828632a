#include "planning/coverage/route_order.h"

#include <algorithm>
#include <limits>

namespace fleetmap::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kE = kPieceEntries;
/// Pieces up to which single-piece moves improve the heuristic's order
/// (each pass is pieces^3 16 steps).
constexpr int kImprovedRoutePieces = 60;

}  // namespace

RouteOrder ExactOrder(const RouteCosts& c) {
  const int n = c.pieces, states = n * kE;
  const size_t masks = size_t{1} << n;
  std::vector<double> dp(masks * states, kInf);
  std::vector<int> parent(masks * states, -1);
  for (int s = 0; s < states; ++s) dp[(size_t{1} << (s / kE)) * states + s] = c.start[s];
  for (size_t mask = 1; mask < masks; ++mask) {
    for (int s = 0; s < states; ++s) {
      const double here = dp[mask * states + s];
      if (here == kInf) continue;
      const double* row = &c.transit[static_cast<size_t>(s) * states];
      for (int b = 0; b < n; ++b) {
        if (mask >> b & 1) continue;
        const size_t next = (mask | size_t{1} << b) * states;
        for (int e = b * kE; e < b * kE + kE; ++e) {
          const double v = here + row[e];
          if (v < dp[next + e]) {
            dp[next + e] = v;
            parent[next + e] = s;
          }
        }
      }
    }
  }
  RouteOrder out;
  out.exact = true;
  out.method = "exact dynamic programming over every order";
  const size_t full = masks - 1;
  int last = 0;
  out.cost = kInf;
  for (int s = 0; s < states; ++s) {
    const double v = dp[full * states + s] + c.end[s];
    if (v < out.cost) {
      out.cost = v;
      last = s;
    }
  }
  size_t mask = full;
  for (int s = last; s >= 0;) {
    out.pieces.push_back(s / kE);
    out.entries.push_back(s % kE);
    const int p = parent[mask * states + s];
    mask &= ~(size_t{1} << (s / kE));
    s = p;
  }
  std::reverse(out.pieces.begin(), out.pieces.end());
  std::reverse(out.entries.begin(), out.entries.end());
  return out;
}

namespace {

/// The best entries for a fixed order (Viterbi over the four entries).
double BestEntries(const RouteCosts& c, const std::vector<int>& order, std::vector<int>* entries) {
  const int n = static_cast<int>(order.size());
  std::vector<double> cost(static_cast<size_t>(n) * kE, kInf);
  std::vector<int> from(static_cast<size_t>(n) * kE, -1);
  for (int e = 0; e < kE; ++e) cost[e] = c.start[order[0] * kE + e];
  for (int k = 1; k < n; ++k) {
    for (int e = 0; e < kE; ++e) {
      const int to = order[k] * kE + e;
      for (int f = 0; f < kE; ++f) {
        const double v = cost[(k - 1) * kE + f] + c.Transit(order[k - 1] * kE + f, to);
        if (v < cost[k * kE + e]) {
          cost[k * kE + e] = v;
          from[k * kE + e] = f;
        }
      }
    }
  }
  double best = kInf;
  int e = 0;
  for (int f = 0; f < kE; ++f) {
    const double v = cost[(n - 1) * kE + f] + c.end[order[n - 1] * kE + f];
    if (v < best) {
      best = v;
      e = f;
    }
  }
  if (entries) {
    entries->assign(n, 0);
    for (int k = n - 1; k >= 0; --k) {
      (*entries)[k] = e;
      e = from[k * kE + e];
    }
  }
  return best;
}

}  // namespace

RouteOrder HeuristicOrder(const RouteCosts& c) {
  const int n = c.pieces, states = n * kE;
  std::vector<char> done(n, 0);
  std::vector<int> order;
  int at = static_cast<int>(std::min_element(c.start.begin(), c.start.end()) - c.start.begin());
  order.push_back(at / kE);
  done[at / kE] = 1;
  while (static_cast<int>(order.size()) < n) {
    int best = -1;
    for (int s = 0; s < states; ++s) {
      if (done[s / kE]) continue;
      if (best < 0 || c.Transit(at, s) < c.Transit(at, best)) best = s;
    }
    order.push_back(best / kE);
    done[best / kE] = 1;
    at = best;
  }
  RouteOrder out;
  out.method = "nearest piece first";
  out.cost = BestEntries(c, order, nullptr);
  if (n <= kImprovedRoutePieces) {
    out.method += ", then single pieces moved while that shortened the route";
    for (bool improved = true; improved;) {
      improved = false;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          if (i == j) continue;
          std::vector<int> moved = order;
          const int piece = moved[i];
          moved.erase(moved.begin() + i);
          moved.insert(moved.begin() + j, piece);
          const double v = BestEntries(c, moved, nullptr);
          if (v < out.cost - 1e-9) {
            out.cost = v;
            order = std::move(moved);
            improved = true;
          }
        }
      }
    }
  }
  out.pieces = order;
  out.cost = BestEntries(c, order, &out.entries);
  return out;
}

double RouteCost(const RouteCosts& c, const std::vector<int>& pieces,
                 const std::vector<int>& entries) {
  double cost = c.start[pieces[0] * kE + entries[0]];
  for (size_t k = 1; k < pieces.size(); ++k) {
    cost += c.Transit(pieces[k - 1] * kE + entries[k - 1], pieces[k] * kE + entries[k]);
  }
  return cost + c.end[pieces.back() * kE + entries.back()];
}

RouteOrder OrderPieces(const RouteCosts& costs) {
  if (costs.pieces <= 0) return {};
  if (costs.pieces <= kExactRoutePieces) return ExactOrder(costs);
  return HeuristicOrder(costs);
}

}  // namespace fleetmap::planning
