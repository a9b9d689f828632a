#pragma once
#include <memory>
#include <vector>

#include "planning/coverage/coverage.h"

namespace fleetmap::planning {

/// Minimum-turn decomposition (issue 20): the part's boustrophedon cells
/// (blocks of rows, or of columns), each split into consecutive pieces swept
/// along the block's lines or across them, whichever takes fewer turns
/// (dynamic programming over the split points); then the pieces' order and
/// each one's entry corner as a small route problem over turns and transit
/// (route_order.h). Photos stay at the grid's cell centres. Both axes are
/// decomposed and the one estimated faster is flown; the plain
/// boustrophedon is kept instead when it flies faster. Under `objective:
/// turns`, "faster" counts each turn kTurnWeightS more (PlanCostS). `detail`
/// says which and how.
std::unique_ptr<CoveragePlanner> MakeDecompositionPlanner();

/// The decomposed plan of some cells, estimated without its route: the
/// pieces' snakes, two turns and a cell's flight a join, a photo a cell
/// (time_s counts each turn TurnCostS).
struct DecompositionEstimate {
  int turns = 0;
  double time_s = 0.0;
};
/// The estimate of the faster axis: how `angle_deg: auto` compares grid
/// angles.
DecompositionEstimate EstimateDecomposition(const Grid& grid, const std::vector<int>& cells,
                                            const CoverageOptions& options, double speed_mps);

}  // namespace fleetmap::planning
