#pragma once
#include <nlohmann/json.hpp>

#include "imaging/mosaic.h"

namespace fleetmap::reports {

/// summary.json `mosaic` and OUT/map/quality.json: registration, accuracy
/// (checkpoints against the surveyed markers, seams), coverage, timing.
nlohmann::json MosaicSummary(const imaging::MosaicReport& report);

}  // namespace fleetmap::reports
