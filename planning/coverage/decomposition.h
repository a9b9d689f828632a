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

}  // namespace fleetmap::planning
