#include "planning/coverage/route_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

namespace fleetmap::planning {
namespace {

/// Random costs between pieces at random places (so that they are roughly
/// metric, as transit is), with noise for the entries.
RouteCosts RandomCosts(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 100.0);
  RouteCosts c;
  c.pieces = n;
  const int states = n * kPieceEntries;
  std::vector<double> x(states), y(states);
  for (int s = 0; s < states; ++s) {
    x[s] = u(rng);
    y[s] = u(rng);
    c.start.push_back(std::hypot(x[s], y[s]));
    c.end.push_back(u(rng) / 4);
  }
  c.transit.resize(static_cast<size_t>(states) * states);
  for (int a = 0; a < states; ++a) {
    for (int b = 0; b < states; ++b) {
      c.transit[static_cast<size_t>(a) * states + b] = std::hypot(x[a] - x[b], y[a] - y[b]) + u(rng) / 10;
    }
  }
  return c;
}

/// Every order and every entry of every piece.
double Exhaustive(const RouteCosts& c) {
  std::vector<int> order(c.pieces);
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    const int combos = 1 << (2 * c.pieces);
    for (int code = 0; code < combos; ++code) {
      std::vector<int> entries(c.pieces);
      for (int k = 0; k < c.pieces; ++k) entries[k] = code >> (2 * k) & 3;
      best = std::min(best, RouteCost(c, order, entries));
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(RouteOrder, DynamicProgrammingEqualsEveryOrder) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 1 + trial % 5;  // up to 5 pieces: 5! x 4^5 routes
    const RouteCosts c = RandomCosts(rng, n);
    const RouteOrder got = OrderPieces(c);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", " + std::to_string(n) + " pieces");
    EXPECT_TRUE(got.exact);
    EXPECT_NEAR(got.cost, Exhaustive(c), 1e-9);
    EXPECT_NEAR(RouteCost(c, got.pieces, got.entries), got.cost, 1e-9);
  }
}

TEST(RouteOrder, HeuristicVisitsEveryPieceOnceWithinAFewPercentOfTheBest) {
  std::mt19937 rng(5);
  double worst = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const int n = kExactRoutePieces + 1;
    const RouteCosts c = RandomCosts(rng, n);
    const RouteOrder exact = ExactOrder(c);
    const RouteOrder heuristic = OrderPieces(c);
    EXPECT_FALSE(heuristic.exact);
    std::vector<int> sorted = heuristic.pieces;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    EXPECT_EQ(sorted, all);
    EXPECT_NEAR(RouteCost(c, heuristic.pieces, heuristic.entries), heuristic.cost, 1e-9);
    EXPECT_GE(heuristic.cost, exact.cost - 1e-9);
    worst = std::max(worst, heuristic.cost / exact.cost);
  }
  EXPECT_LT(worst, 1.15);
}

}  // namespace
}  // namespace fleetmap::planning
