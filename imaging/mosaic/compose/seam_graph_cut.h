#pragma once
#include <memory>

#include "imaging/mosaic/compose/seam_finder.h"

namespace fleetmap::imaging {

/// The graph-cut finder (seam_graph_cut.cc).
std::unique_ptr<SeamFinder> MakeGraphCutSeamFinder();

}  // namespace fleetmap::imaging
