#pragma once
#include <string>
#include <vector>

namespace fleetmap::planning {

/// The order in which to visit pieces, each entered in one of its
/// `kPieceEntries` ways (a snake's four corners), as a small route problem:
/// minimise start + transitions + end.
inline constexpr int kPieceEntries = 4;

struct RouteCosts {
  int pieces = 0;
  /// Indexed by piece * kPieceEntries + entry.
  std::vector<double> start;  ///< from the vehicle's entry point
  std::vector<double> end;    ///< from the piece's exit to the goal
  /// [from * (pieces * kPieceEntries) + to]: the exit of `from` to the entry of `to`.
  std::vector<double> transit;
  double Transit(int from, int to) const {
    return transit[static_cast<size_t>(from) * pieces * kPieceEntries + to];
  }
};

struct RouteOrder {
  std::vector<int> pieces;   ///< visiting order
  std::vector<int> entries;  ///< each visited piece's entry
  double cost = 0.0;
  bool exact = false;        ///< dynamic programming over every order
  std::string method;        ///< how the order was found
};

/// Pieces up to which the order is found exactly (Held-Karp dynamic
/// programming over subsets; 2^n n^2 16 steps).
inline constexpr int kExactRoutePieces = 10;

/// The visiting order: exact up to kExactRoutePieces pieces, else nearest
/// neighbour improved by moving single pieces (or-opt), each order's
/// entries chosen exactly (Viterbi).
RouteOrder OrderPieces(const RouteCosts& costs);

/// The two methods OrderPieces chooses between, for the tests and bench.
RouteOrder ExactOrder(const RouteCosts& costs);
RouteOrder HeuristicOrder(const RouteCosts& costs);

/// Cost of visiting `order`'s pieces with its entries.
double RouteCost(const RouteCosts& costs, const std::vector<int>& pieces,
                 const std::vector<int>& entries);

}  // namespace fleetmap::planning
